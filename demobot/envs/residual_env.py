"""The residual-RL environment of report sec. 3.2 as a batched TorchRL ``EnvBase``.

One world per batch entry, all on the simulator's device. Action = residual Delta_a [N, nu]; the
executed joint target is a = a_demo + clip(Delta_a, +-residual_clip), clamped to the joint ranges,
tracked through the actuator plug-in every physics substep. An episode walks the prior's temporal
segments: reaching segment i's sub-goal advances to i+1 (its terminal state is offered to the reset
plug-in) and a_demo restarts from that segment's first frame; finishing the last segment is success;
a segment that times out or drops its object fails (terminated; ``env.timeout_terminal=false``
makes a timeout truncated, bootstrapped).

Observation (float32, see :attr:`obs_layout`): actuated q, q_dot, every object's keypoints (relative to
the table top) and velocities, the one-hot segment id, the phase within the segment, the current and
next demo action, and the current segment's sub-goal keypoints.
"""
from __future__ import annotations

import torch
from tensordict import TensorDict
from torchrl.data import Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from demobot.components import Components
from demobot.envs.config import EnvConfig
from demobot.envs.prior import MotionPrior
from demobot.envs.readout import SceneReader
from demobot.envs.rewards import assembly_frame, pair_rewards
from demobot.envs.step_graph import CapturedCall
from demobot.envs.subgoals import GOAL, SubGoals, per_world_thresholds
from demobot.errors import ConfigError
from demobot.tasks.spec import STAGE_TYPES


class ResidualEnv(EnvBase):
    def __init__(self, comps: Components, prior: MotionPrior, cfg: EnvConfig):
        sim = comps.sim
        super().__init__(device=sim.device, batch_size=torch.Size([sim.num_worlds]))
        self.c, self.sim, self.cfg, self.task = comps, sim, cfg, comps.task
        if prior.num_segments != self.task.sub_goals:
            raise ConfigError(f"env: the prior has {prior.num_segments} segments, task '{self.task.task_name}' "
                              f"{self.task.sub_goals}")
        dev, info = sim.device, sim.info
        self.n, self.nu = sim.num_worlds, sim.nu
        self.joint_names = info.actuator_joint_names()
        self.reader = SceneReader(sim)
        prior = prior.to(dev)
        home = torch.as_tensor(info.home_qpos, dtype=torch.float32, device=dev)[self.reader.qpos_adr]
        self.prior = prior if cfg.motion_prior else prior.without_demo(home)
        # the hole object's frame keypoints for the peg's rewards (goal_relative) and env.assembly_goal=hole; None
        # without an assembly
        self.assembly_frame = assembly_frame(self.task, info, dev)
        if cfg.assembly_goal == "hole" and self.assembly_frame is None:
            raise ConfigError(f"env.assembly_goal=hole: task '{self.task.task_name}' has no task.assembly (peg, hole)")
        self.subgoals = SubGoals(self.task, comps.scene, self.prior, dev, cfg.grasp_region,
                                 self.assembly_frame if cfg.assembly_goal == "hole" else None, cfg.reach_twist_free)
        self.dt = cfg.decimation * float(sim.model.opt.timestep)
        S = self.prior.num_segments
        self.seg_duration = self.prior.seg_duration.to(dev)  # [S] s; computed once, read every step
        self.seg_timeout = cfg.segment_timeout * self.seg_duration + cfg.timeout_pad_s  # [S]
        # [S], by each segment's stage: the earliest time in it its sub-goal counts (reach_min_phase, goal_min_phase
        # of the demo's segment) and how long its condition must hold (lift_hold_s, goal_hold_s)
        def by_stage(values: dict) -> torch.Tensor:
            return torch.tensor([float(values.get(st, 0.0)) for st in STAGE_TYPES], device=dev)[self.prior.seg_stage]

        self.seg_min_t = by_stage({"reach": cfg.reach_min_phase, "goal": cfg.goal_min_phase}) * self.seg_duration
        self.seg_hold = by_stage({"grasp_and_lift": cfg.lift_hold_s, "goal": cfg.goal_hold_s})
        self.episode_timeout = cfg.segment_timeout * self.prior.duration + cfg.timeout_pad_s
        rng = torch.as_tensor(info.joint_range, dtype=torch.float32, device=dev)
        self.q_lo, self.q_hi = rng[:, 0], rng[:, 1]
        self.hand_dims = [torch.as_tensor(r.actuator_ids[r.n_arm:], dtype=torch.long, device=dev) for r in info.robots]
        self.open_pose = torch.zeros(self.nu, device=dev).clamp(self.q_lo, self.q_hi)
        self.squeeze = self._squeeze_table(info) if cfg.hold_squeeze is not None else None  # [S, nu] or None
        self.residual_keep = self._idle_robots_zeroed(info)  # [S, nu] or None (every robot's residual throughout)
        self.switch_from = None if self.task.switch_segment is None else self.task.switch_segment - 1
        self.sync = "sync" in self.task.bonuses
        # per-world episode state
        z = dict(device=dev)
        self.seg = torch.zeros(self.n, dtype=torch.long, **z)
        self.seg_t = torch.zeros(self.n, **z)
        self.start_seg = torch.zeros(self.n, dtype=torch.long, **z)
        self.first_hit = torch.full((self.n, len(self.subgoals.pairs)), -1.0, **z)  # B_sync: time of each pair's goal
        self.held = torch.zeros(self.n, len(self.subgoals.pairs), **z)  # s each pair's condition has held (lift_hold_s, goal_hold_s)
        self.ep_return = torch.zeros(self.n, **z)
        self.ep_len = torch.zeros(self.n, dtype=torch.long, **z)
        self.success = torch.zeros(self.n, dtype=torch.bool, **z)
        self.top_start = torch.zeros(self.n, len(self.reader.objects), **z)  # each object's highest keypoint at reset
        self.switch_offset = torch.zeros(self.n, self.nu, **z)  # env.switch_blend_s: a_demo's offset at the last switch
        self.blend_into = self._blend_segments()  # [S] bool: the segments whose switch in blends (switch_blend_into)
        self._check_segment_thresholds()
        self.stats = EpisodeStats(list(comps.rewards.terms), dev, self.n, labels=list(self.prior.labels),
                                  seg_stage=self.prior.seg_stage)
        # s0: the robots stand at the prior's first frame, so a_demo starts where they are
        comps.reset.set_robot_start(self.reader.qpos_adr, self.prior.q[0])
        self._step_call = CapturedCall(self._step_tensors, dev, comps.generator, enabled=cfg.cuda_graph)
        self._reset_call = CapturedCall(self._reset_tensors, dev, comps.generator, enabled=cfg.cuda_graph)
        # made once: a tensor from Python data is a host-to-device copy, which a CUDA graph cannot hold
        self._table_top_point = torch.tensor([0.0, 0.0, self.subgoals.table_top], device=dev)
        self.obs_layout = self._layout(S)
        self.obs_dim = sum(k for _, k in self.obs_layout)
        self._make_specs()

    # --- specs ------------------------------------------------------------------------------------
    def _layout(self, S: int) -> list[tuple[str, int]]:
        kp = [(f"{o}/keypoints", 3 * k) for o, k in self.reader.num_keypoints.items()]
        vel = [(f"{o}/velocity", 6) for o in self.reader.objects]
        goal = [(f"{o}/subgoal_keypoints", 3 * k) for o, k in self.reader.num_keypoints.items()]
        return ([("q", self.nu), ("qd", self.nu)] + kp + vel + [("segment_onehot", S), ("phase", 1),
                ("a_demo", self.nu), ("a_demo_next", self.nu)] + goal
                + [(f"{o}/palm", 3) for _, o in self.subgoals.pairs]
                + [(f"{o}/palm_to_reach_target", 3) for _, o in self.subgoals.pairs])

    def _make_specs(self):
        n, dev = self.n, self.device
        self.observation_spec = Composite(observation=Unbounded((n, self.obs_dim), device=dev), shape=(n,), device=dev)
        self.action_spec = Unbounded((n, self.nu), device=dev)
        self.reward_spec = Unbounded((n, 1), device=dev)
        flag = Categorical(2, (n, 1), dtype=torch.bool, device=dev)
        self.done_spec = Composite(done=flag, terminated=flag.clone(), truncated=flag.clone(), shape=(n,), device=dev)

    def _set_seed(self, seed):
        if seed is not None:
            self.c.generator.manual_seed(int(seed))
        return seed

    # --- thresholds and targets ------------------------------------------------------------------
    def thresholds(self) -> dict:
        th = {"delta_reach": self.cfg.delta_reach, "delta_reach_rot": self.cfg.delta_reach_rot,
              "delta_lift": self.cfg.delta_lift, "delta_goal": self.cfg.delta_goal}
        for cur in self.c.curricula.values():
            th.update(cur.thresholds())
        if self.cfg.delta_reach_rot is None:  # off: the reach is the palm's position alone, curriculum or not
            del th["delta_reach_rot"]
        return th

    def _clock(self) -> torch.Tensor:
        """Time into the segment (temporal segments) or into the episode (no_segment), [N] s."""
        return self.seg_t if self.cfg.temporal_segments else self.sim.get("time").float()

    def demo_action(self, ahead: float = 0.0) -> torch.Tensor:
        t = self._clock() + ahead
        a = self.prior.action(self.seg, t, self.cfg.temporal_segments)
        if self.cfg.switch_blend_s is None or not self.cfg.temporal_segments:
            return a
        fade = (1.0 - t / self.cfg.switch_blend_s).clamp(min=0.0).unsqueeze(1)
        return a + fade * self.switch_offset

    def _blend_switch(self, before: torch.Tensor, advance: torch.Tensor) -> None:
        """env.switch_blend_s: the worlds of ``advance`` keep a_demo at ``before`` (at a switch the old segment's
        a_demo at this step's end, at a reset the robot's posture) as an offset to their segment's first frame,
        which fades out over the blend. Into a segment env.switch_blend_into leaves out, the offset is cleared
        (a blend still fading from the switch before would otherwise start again at full)."""
        start = self.prior.action(self.seg, torch.zeros_like(self.seg_t), True)
        blend = (advance & self.blend_into[self.seg]).unsqueeze(1)
        offset = torch.where(advance.unsqueeze(1), torch.zeros((), device=self.device), self.switch_offset)
        self.switch_offset.copy_(torch.where(blend, before - start, offset))

    def _idle_robots_zeroed(self, info) -> torch.Tensor | None:
        """[S, nu]: 0 on the joints of each robot that is idle in segment s, and on every arm's joints in the
        segments of env.arm_on_prior, else 1; None when nothing is ever zeroed. Idle: its part is over (it acts in no
        segment from s on; env.finished_robot_residual=false) or has not begun (it acts in no segment up to s;
        env.waiting_robot_residual=false)."""
        on_prior = self.cfg.arm_on_prior
        if on_prior is not None:
            labels = list(self.prior.labels)
            unknown = [lb for lb in on_prior if lb not in labels]
            if unknown or isinstance(on_prior, str):
                raise ConfigError(f"env.arm_on_prior: {unknown or on_prior!r} not a list of task "
                                  f"'{self.task.task_name}''s segments {labels}")
        if self.cfg.finished_robot_residual and self.cfg.waiting_robot_residual and not on_prior:
            return None
        acting = self.subgoals.acting.int()  # [S, R]
        keep_r = torch.ones_like(acting)
        if not self.cfg.finished_robot_residual:
            keep_r &= acting.flip(0).cummax(0).values.flip(0)  # acts in segment s or after
        if not self.cfg.waiting_robot_residual:
            keep_r &= acting.cummax(0).values  # acts in segment s or before
        keep = torch.ones(self.prior.num_segments, self.nu, device=self.device)
        for r, robot in enumerate(info.robots):
            keep[:, torch.as_tensor(robot.actuator_ids, device=self.device)] = keep_r[:, r, None].float()
        for lb in on_prior or []:
            for robot in info.robots:
                keep[self.prior.labels.index(lb), torch.as_tensor(robot.actuator_ids[:robot.n_arm], device=self.device)] = 0.0
        return keep

    def _check_segment_thresholds(self) -> None:
        """A curriculum's ``segments`` must name the task's segments (its thresholds' ``<key>@<label>``)."""
        labels = list(self.prior.labels)
        for name, cur in self.c.curricula.items():
            unknown = sorted({k.split("@", 1)[1] for k in cur.thresholds() if "@" in k} - set(labels))
            if unknown:
                raise ConfigError(f"curriculum.{name}.segments: {unknown} not among task "
                                  f"'{self.task.task_name}''s segments {labels}")

    def _blend_segments(self) -> torch.Tensor:
        into = self.cfg.switch_blend_into
        labels = list(self.prior.labels)
        if into is None:
            return torch.ones(len(labels), dtype=torch.bool, device=self.device)
        unknown = sorted(set(into) - set(labels))
        if unknown:
            raise ConfigError(f"env.switch_blend_into: {unknown} not among task '{self.task.task_name}''s segments {labels}")
        into = set(into)
        return torch.tensor([lb in into for lb in labels], dtype=torch.bool, device=self.device)

    def _squeeze_table(self, info) -> torch.Tensor:
        """[S, nu]: env.hold_squeeze on the flexion joints of each robot in the goal segments where it carries its
        object: the demo has the object in the air at the segment's start or end (async's release of the placed
        base is not squeezed, its placing is; a peg inserted into a base on the table is)."""
        sg = self.subgoals
        air = sg.in_air(self.cfg.drop_height).cpu()  # [S, P] at each segment's keyframe
        carried = air | torch.cat([torch.zeros_like(air[:1]), air[:-1]])  # ... or at its start
        carried &= sg.active.cpu() & (self.prior.seg_stage == GOAL).cpu()[:, None]
        table = torch.zeros(self.prior.num_segments, self.nu)
        for p, (r, _) in enumerate(sg.pairs):
            segs = carried[:, p].nonzero().flatten()
            table[segs[:, None], torch.as_tensor(info.robots[r].flexion_actuators())[None]] = self.cfg.hold_squeeze
        return table.to(self.device)

    def targets(self, residual: torch.Tensor) -> torch.Tensor:
        return self.targets_and_velocity(residual)[0]

    def targets_and_velocity(self, residual: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor | None]:
        """Joint targets a [N, nu] and their velocity reference qd_des (the actuator model's q_dot_des).

        qd_des is the demo's own velocity over the coming control step where a = a_demo + Delta_a holds
        (zero where a joint limit or a curriculum replaced the target): without it the PD's damping
        term brakes every demo motion and the arms lag the prior by up to 0.5 rad (measured on the sync
        demo, tests/envs/test_prior_tracking.py). None when ``env.velocity_feedforward`` is off.
        """
        clip = self.cfg.residual_clip
        delta = residual if clip is None else residual.clamp(-clip, clip)
        if self.residual_keep is not None:  # env.finished/waiting_robot_residual false, or env.arm_on_prior
            delta = delta * self.residual_keep[self.seg]
        a_demo = self.demo_action()
        wanted = a_demo + delta if self.squeeze is None else a_demo + delta + self.squeeze[self.seg]
        target = torch.minimum(torch.maximum(wanted, self.q_lo), self.q_hi)
        stage = self.prior.seg_stage[self.seg]
        for r, dims in enumerate(self.hand_dims):  # curricula see each robot's stage only where it acts
            stage_r = torch.where(self.subgoals.acting[self.seg, r], stage, -1)
            for cur in self.c.curricula.values():
                target = cur.modify_targets(target, stage_r, dims, self.open_pose[dims])
        if not self.cfg.velocity_feedforward:
            return target, None
        qd_des = (self.demo_action(self.dt) - a_demo) / self.dt
        return target, torch.where(target == wanted, qd_des, torch.zeros((), device=self.device))

    # --- observation -----------------------------------------------------------------------------
    def observe(self, rd=None) -> torch.Tensor:
        rd = rd or self.reader.read()
        top = self._table_top_point
        S = self.prior.num_segments
        onehot = torch.nn.functional.one_hot(self.seg, S).float()
        if self.cfg.temporal_segments:
            phase = self.seg_t / self.seg_duration[self.seg]
        else:
            onehot = torch.zeros_like(onehot)  # one monolithic trajectory: no segment conditioning
            phase = self.sim.get("time").float() / self.prior.duration
        parts = [rd.q, rd.qd]
        parts += [(rd.kp[o] - top).flatten(1) for o in self.reader.objects]
        parts += [rd.vel[o] for o in self.reader.objects]
        parts += [onehot, phase.unsqueeze(1), self.demo_action(), self.demo_action(self.dt)]
        parts += [(self.subgoals.goal_keypoints(rd, self.seg, o) - top).flatten(1) for o in self.reader.objects]
        # where each hand is and where its reach target is: r_reach's and the reach sub-goal's quantity,
        # which an MLP would otherwise have to compose from q (the arm's kinematics) and the keypoints
        palm = self.subgoals.palms(rd)
        parts += [(palm - top).flatten(1), (self.subgoals.reach_targets(rd, self.seg) - palm).flatten(1)]
        obs = torch.cat(parts, 1)
        return torch.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0)  # a faulted world is reset next

    # --- reset -------------------------------------------------------------------------------------
    def _reset(self, tensordict=None, **kwargs):
        mask = None if tensordict is None else tensordict.get("_reset", None)
        mask = torch.ones(self.n, dtype=torch.bool, device=self.device) if mask is None else mask.reshape(self.n)
        return self._reset_output(self.reset_worlds(mask))

    def maybe_reset(self, tensordict: TensorDict) -> TensorDict:
        """Reset the worlds that are done (``step_and_maybe_reset``'s second half), by mask.

        TorchRL's own version asks ``any(done)`` on the host every step and then resets through
        ``_reset``; :meth:`reset_where` does the same work for every world with masks, so on the GPU
        nothing waits for the device. On the CPU that test costs nothing and saves a forward of every
        world on steps where none is done."""
        done = tensordict.get("done").reshape(self.n)
        if self.device.type == "cpu" and not bool(done.any()):
            return tensordict
        return self.reset_where(tensordict, done)

    def reset_where(self, tensordict: TensorDict, done: torch.Tensor) -> TensorDict:
        """Reset the worlds of ``done`` [N] and put their first observation and cleared flags in ``tensordict``."""
        obs, = self._reset_call(self._graph_key(), done, tensordict.get("observation"))
        tensordict.set("observation", obs)
        d1 = done.unsqueeze(1)
        for k in ("done", "terminated", "truncated"):
            tensordict.set(k, tensordict.get(k) & ~d1)
        return tensordict

    def _reset_tensors(self, done: torch.Tensor, obs: torch.Tensor) -> tuple[torch.Tensor]:
        rd = self.reset_worlds(done)
        return (torch.where(done.unsqueeze(1), self.observe(rd), obs),)

    def _graph_key(self) -> tuple:
        """What a captured call bakes in as Python values (step_graph.py): the sub-goal thresholds."""
        return tuple(sorted(self.thresholds().items()))

    def _reset_output(self, rd=None) -> TensorDict:
        false = torch.zeros(self.n, 1, dtype=torch.bool, device=self.device)
        return TensorDict({"observation": self.observe(rd), "done": false, "terminated": false.clone(),
                           "truncated": false.clone()}, batch_size=self.batch_size, device=self.device)

    def reset_worlds(self, mask: torch.Tensor):
        """Reset the masked worlds through the reset plug-in: failures may restart from a stored state.
        Returns the scene's readout after the reset (the first observation is made from it)."""
        # masks throughout, no index lists: nothing here waits for the device (one CUDA graph on the GPU).
        # A success (failed segment -1) has no predecessor to restart from.
        failed = torch.where(self.success, -1, self.seg)
        start = self.c.reset.reset(self.sim, mask, failed_segment=failed).to(self.device)
        self.sim.clear_overflow(mask)  # a world restored from a stored state has not been through reset_data
        self.c.actuator.resample(mask)
        # the episode state is written in place (copy_), never reassigned: a captured CUDA graph of the
        # step reads and writes these same buffers on every replay (tests/envs/test_in_place_state.py)
        self.seg.copy_(torch.where(mask, start, self.seg))
        self.start_seg.copy_(torch.where(mask, start, self.start_seg))
        self.seg_t.masked_fill_(mask, 0.0)
        self.first_hit.masked_fill_(mask.unsqueeze(1), -1.0)
        self.held.masked_fill_(mask.unsqueeze(1), 0.0)
        self.ep_return.masked_fill_(mask, 0.0)
        self.ep_len.masked_fill_(mask, 0)
        self.success.masked_fill_(mask, False)
        rd = self.reader.read()
        if self.cfg.switch_blend_s is not None:
            # a stored state does not carry the prior it was reached under: a_demo starts from the posture the
            # robot stands in (at s0 that is the prior's first frame: no offset) and fades into the demo
            self._blend_switch(rd.q, mask)
        self.top_start.copy_(torch.where(mask.unsqueeze(1), self._keypoint_z(rd, torch.amax), self.top_start))
        return rd

    def _keypoint_z(self, rd, reduce) -> torch.Tensor:
        """[N, objects]: ``reduce`` (torch.amin / torch.amax) of each object's keypoint heights."""
        return torch.stack([reduce(rd.kp[o][..., 2], -1) for o in self.reader.objects], 1)

    # --- step --------------------------------------------------------------------------------------
    def _step(self, tensordict):
        obs, reward, done, terminated, truncated = self._step_call(self._graph_key(), tensordict.get("action"))
        self.stats.count_step(self.n)  # host bookkeeping: not part of a captured graph
        return TensorDict({"observation": obs, "reward": reward, "done": done, "terminated": terminated,
                           "truncated": truncated}, batch_size=self.batch_size, device=self.device)

    def _after_phase(self, done_seg: torch.Tensor, hit: torch.Tensor, seg: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(done_seg, hit) with a reach counted only once the segment's clock, at this step's end, is past
        ``env.reach_min_phase`` of the demo's reach, and a goal only once past ``env.goal_min_phase`` of its
        segment: the prior has (nearly) arrived, so the residual is small and the next segment's first frame
        is near where the prior stands (a jump there throws the hand, or turns the object in the grasp)."""
        if (self.cfg.reach_min_phase <= 0 and self.cfg.goal_min_phase <= 0) or not self.cfg.temporal_segments:
            return done_seg, hit
        early = self.seg_t + self.dt < self.seg_min_t[seg] - 1e-6
        hit = hit & ~early.unsqueeze(1)
        return self.subgoals.completed(hit, seg), hit

    def _held(self, done_seg: torch.Tensor, hit: torch.Tensor, seg: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(done_seg, hit) with a grasp_and_lift condition counted only once it has held ``env.lift_hold_s`` on
        end (the object carried up, not tossed past delta_lift, which the instant condition takes) and a goal
        condition only once it has held ``env.goal_hold_s`` (the object brought to its keyframe's pose and kept
        there, not swept through it)."""
        if self.cfg.lift_hold_s <= 0 and self.cfg.goal_hold_s <= 0:
            return done_seg, hit
        self.held.copy_(torch.where(hit, self.held + self.dt, torch.zeros((), device=self.device)))
        hit = hit & (self.held >= self.seg_hold[seg].unsqueeze(1) - 1e-6)
        return self.subgoals.completed(hit, seg), hit

    def _step_tensors(self, action: torch.Tensor) -> tuple:
        """The step's work on tensors alone (one CUDA graph with ``env.cuda_graph``)."""
        target, qd_des = self.targets_and_velocity(action)
        self.sim.step(self.cfg.decimation, self.c.actuator.control(target, qd_des))
        nan, overflow = self.sim.nan(), self.sim.overflow()
        speed = self.sim.get("qvel").abs().amax(1)  # [N] the fastest joint or free-body component
        blowup = speed > self.cfg.max_qvel if self.cfg.max_qvel is not None else torch.zeros_like(nan)
        fault = nan | overflow | blowup
        rd = self.reader.read()
        seg = self.seg.clone()  # this step's segment; self.seg advances in place below
        th = per_world_thresholds(self.thresholds(), seg, self.prior.labels)  # a curriculum's segments: [N] tensors
        pq = self.subgoals.quantities(rd, seg)
        done_seg, hit = self._held(*self._after_phase(*self.subgoals.reached(pq, seg, th), seg), seg)
        self.seg_t.add_(self.dt)
        t = self._clock()
        self.first_hit.copy_(torch.where(hit & (self.first_hit < 0), t.unsqueeze(1), self.first_hit))
        events = {"segment_success": done_seg}
        if self.sync:
            hits = torch.where(self.subgoals.active[seg], self.first_hit, float("nan"))
            spread = hits.nan_to_num(-1e9).amax(1) - hits.nan_to_num(1e9).amin(1)
            several = self.subgoals.active[seg].sum(1) > 1
            events["sync"] = done_seg & several & (spread < self.cfg.sync_window_s)
        if self.switch_from is not None:
            events["switch"] = done_seg & (seg == self.switch_from)
        reward, parts = pair_rewards(self, rd, pq, seg, th, events)
        reward = torch.where(fault, torch.zeros((), device=self.device), reward)

        last = seg == self.prior.num_segments - 1
        success = done_seg & last & ~fault
        advance = done_seg & ~last & ~fault
        self.c.reset.record_success(self.sim, advance, seg)  # masked: no test of advance.any() on the host
        before = self.demo_action() if self.cfg.switch_blend_s is not None else None  # the old segment's, at t + dt
        self.seg.add_(advance.long())
        self.seg_t.masked_fill_(advance, 0.0)
        if before is not None:
            self._blend_switch(before, advance)
        self.first_hit.masked_fill_(advance.unsqueeze(1), -1.0)
        self.held.masked_fill_(advance.unsqueeze(1), 0.0)
        fell = (self._keypoint_z(rd, torch.amin) < self.subgoals.table_top - self.cfg.fall_height).any(1)
        dropped = self.subgoals.dropped(pq, seg, self.cfg.drop_height) & ~done_seg
        if self.cfg.topple_drop is not None:  # knocked over before it was held: this episode cannot succeed
            sank = (self.top_start - self._keypoint_z(rd, torch.amax) > self.cfg.topple_drop).any(1)
            dropped = dropped | (sank & (self.prior.seg_stage[seg] != GOAL) & ~done_seg)
        if self.cfg.temporal_segments:
            timeout = self.seg_t > self.seg_timeout[self.seg]
        else:
            timeout = self.sim.get("time").float() > self.episode_timeout
        ended = success | fault | fell | dropped
        timed_out = timeout & ~ended
        # the time in the segment is observed (phase), so its timeout is part of the task: a failure whose
        # future is nothing. Bootstrapping it values failing like going on (env.timeout_terminal).
        if self.cfg.timeout_terminal:
            terminated, truncated = ended | timed_out, torch.zeros_like(timed_out)
        else:
            terminated, truncated = ended, timed_out
        self.success.copy_(success)
        self.ep_return += reward
        self.ep_len += 1
        done = terminated | truncated
        self.stats.step(reward, parts, fault, overflow, nan, seg=seg, blowup=blowup, speed=speed,
                        seg_ok=done_seg & ~fault, seg_fail=done & ~success & ~done_seg)
        self.stats.episodes(done, self.seg + success.long(), self.start_seg, success, self.ep_return,
                            self.ep_len, fell | dropped, timed_out)
        # a faulted world is reset next: its last observation is only the terminal one (not bootstrapped), zeroed
        # like NaN so a blown-up state's velocities reach neither the value net's batch nor anything else
        obs = torch.where(fault.unsqueeze(1), torch.zeros((), device=self.device), self.observe(rd))
        return (obs, reward.unsqueeze(1), done.unsqueeze(1), terminated.unsqueeze(1), truncated.unsqueeze(1))

    # --- state for checkpoints -----------------------------------------------------------------------
    def state_dict(self) -> dict:
        return {"sim": {f: getattr(self.sim.snapshot(), f).cpu() for f in ("qpos", "qvel", "act", "ctrl",
                                                                          "qacc_warmstart", "time")},
                # copies: the state is updated in place, and .cpu() of a CPU tensor is the tensor itself
                "episode": {k: getattr(self, k).to("cpu", copy=True) for k in _EPISODE_FIELDS},
                "actuator": {k: v.to("cpu", copy=True) for k, v in self.c.actuator.state_dict().items()},
                "reset": self.c.reset.state_dict(),
                "curricula": {k: c.state_dict() for k, c in self.c.curricula.items()},
                "generator": self.c.generator.get_state()}

    def load_state_dict(self, state: dict) -> None:
        from demobot.sim.base import SimState

        self.sim.restore(SimState(**{k: v.to(self.device) for k, v in state["sim"].items()}))
        for k in _EPISODE_FIELDS:
            if k in state["episode"]:
                getattr(self, k).copy_(state["episode"][k])
            elif k == "top_start":  # a checkpoint from before the topple check: where the objects stand now
                self.top_start.copy_(self._keypoint_z(self.reader.read(), torch.amax))
        self.c.actuator.load_state_dict({k: v.to(self.device) for k, v in state["actuator"].items()})
        self.c.reset.load_state_dict(state["reset"])
        for k, c in self.c.curricula.items():
            if k in state["curricula"]:  # a curriculum added on resume (reach_rot_threshold) starts at its start
                c.load_state_dict(state["curricula"][k])
        self.c.generator.set_state(state["generator"])


# "held" (lift_hold_s) and "switch_offset" (switch_blend_s) are missing from older checkpoints: they then stay
# at zero, as at a segment's start
_EPISODE_FIELDS = ("seg", "seg_t", "start_seg", "first_hit", "held", "ep_return", "ep_len", "success", "top_start",
                   "switch_offset")


class EpisodeStats:
    """What the trainer logs: per-step reward terms and faults, and each finished episode's outcome.

    Everything a step writes stays on the device in fixed buffers, updated in place: sums, and a ring of
    ``capacity`` steps of every world's episode outcome with its done mask (which ended episodes are
    selected, ``v[done]``, is known only on the device). The host counts the steps (:meth:`count_step`,
    called by ``ResidualEnv._step`` after the step's device work, which a CUDA graph may replay) and reads
    the ring when :attr:`finished` is asked for or when the ring is full: one host sync per read, not
    per step."""

    _OUTCOMES = (("subgoals", torch.long), ("start", torch.long), ("success", torch.bool), ("return", torch.float32),
                 ("length", torch.long), ("dropped", torch.bool), ("timeout", torch.bool))

    def __init__(self, terms: list[str], device, num_worlds: int, labels: list[str], seg_stage: torch.Tensor,
                 capacity: int = 64):
        self.terms, self.device, self.capacity = terms, device, int(capacity)
        z = lambda: torch.zeros((), device=self.device)  # noqa: E731
        self.reward = z()
        self.term_sums = {k: z() for k in self.terms}
        self.faults, self.overflow, self.nan, self.blowup = z(), z(), z(), z()
        self.max_qvel = z()  # the largest finite |qvel| component any world had since the last pop
        # per segment: segments completed / ended there unfinished (the threshold curricula's metrics); each
        # table-2 stage's counts are their sums over its segments (seg_stage [S]), so a curriculum with
        # ``segments`` (async's handle reach apart from its base's) and one on the whole stage read the same counts
        self.labels, self.seg_stage = list(labels), seg_stage
        self.seg_ok = torch.zeros(len(self.labels), device=device)
        self.seg_fail = torch.zeros(len(self.labels), device=device)
        K, N = self.capacity, int(num_worlds)
        self._ring_done = torch.zeros(K, N, dtype=torch.bool, device=device)
        self._ring = {k: torch.zeros(K, N, dtype=t, device=device) for k, t in self._OUTCOMES}
        self._slot = torch.zeros(1, dtype=torch.long, device=device)  # the next ring row (device side)
        self._start, self._n = 0, 0  # host side: the oldest unread row and how many are unread
        self.clear()

    def _sums(self) -> list[torch.Tensor]:
        return [self.reward, *self.term_sums.values(), self.faults, self.overflow, self.nan, self.blowup,
                self.max_qvel, self.seg_ok, self.seg_fail]

    def clear(self):
        """Zero the sums in place and drop what the ring holds unread."""
        self.steps = 0
        for v in self._sums():
            v.zero_()
        self._start, self._n = (self._start + self._n) % self.capacity, 0
        self._finished: list[dict] = []

    def step(self, reward, parts, fault, overflow, nan, seg, seg_ok, seg_fail, blowup, speed):
        self.seg_ok.index_add_(0, seg, seg_ok.float())
        self.seg_fail.index_add_(0, seg, seg_fail.float())
        self.reward += reward.sum()
        for k, v in parts.items():
            self.term_sums[k] += v.sum()
        self.faults += fault.sum()
        self.overflow += overflow.sum()
        self.nan += nan.sum()
        self.blowup += blowup.sum()
        self.max_qvel.copy_(torch.maximum(self.max_qvel, speed.nan_to_num(0.0, 0.0, 0.0).amax()))

    def episodes(self, done, subgoals, start, success, ret, length, dropped, timeout):
        """Write this step's outcome of every world and its done mask into the ring's next row."""
        row = self._slot
        self._ring_done.index_copy_(0, row, done.reshape(1, -1))
        for (k, t), v in zip(self._OUTCOMES, (subgoals, start, success, ret, length, dropped, timeout)):
            self._ring[k].index_copy_(0, row, v.reshape(1, -1).to(t))
        self._slot.copy_((row + 1) % self.capacity)

    def count_step(self, num_worlds: int) -> None:
        """Host bookkeeping of one step: its env steps, and its ring row (read out before it is overwritten)."""
        self.steps += num_worlds
        self._n += 1
        if self._n == self.capacity:
            self._read()

    def _read(self) -> None:
        if not self._n:
            return
        rows = (torch.arange(self._n) + self._start) % self.capacity  # oldest first
        done = self._ring_done[rows.to(self._ring_done.device)].cpu()
        if done.any():
            world = torch.arange(done.shape[1]).expand_as(done)
            out = {"world": world[done]}
            out.update({k: v[rows.to(v.device)].cpu()[done] for k, v in self._ring.items()})
            self._finished.append(out)
        self._start, self._n = (self._start + self._n) % self.capacity, 0

    @property
    def finished(self) -> list[dict]:
        """Each step's ended episodes, on the CPU, in (step, world) order."""
        self._read()
        return self._finished

    def _by_stage(self, per_segment: torch.Tensor) -> torch.Tensor:
        """[len(STAGE_TYPES)]: per-segment counts summed over each stage's segments."""
        return torch.zeros(len(STAGE_TYPES), device=per_segment.device).index_add_(0, self.seg_stage, per_segment)

    def pop(self) -> dict:
        """Means since the last pop; episode metrics over the episodes that ended in that time."""
        n = max(self.steps, 1)
        out = {"reward/total": float(self.reward) / n,
               **{f"reward/{k}": float(v) / n for k, v in self.term_sums.items()},
               "faults/worlds_reset": float(self.faults), "faults/overflow": float(self.overflow),
               "faults/nan": float(self.nan), "faults/blowup": float(self.blowup),
               "faults/max_qvel": float(self.max_qvel)}
        ok, attempts = self._by_stage(self.seg_ok).tolist(), self._by_stage(self.seg_ok + self.seg_fail).tolist()
        for name, k, a in zip(STAGE_TYPES, ok, attempts):  # reach_success_rate, ..., goal_success_rate
            out[f"{name}_success_rate"] = k / a if a else 0.0  # drive reach_threshold and goal_threshold
            out[f"{name}_attempts"] = a
        ok, attempts = self.seg_ok.tolist(), (self.seg_ok + self.seg_fail).tolist()
        for label, k, a in zip(self.labels, ok, attempts):  # a curriculum with ``segments`` reads its own
            out[f"segment/{label}_success_rate"] = k / a if a else 0.0
            out[f"segment/{label}_attempts"] = a
        nan = float("nan")
        out.update({"episodes": 0, "subgoals_reached": nan, "subgoals_reached_all": nan, "success_rate": nan,
                    "episode_return": nan, "episode_length": nan, "dropped_rate": nan, "timeout_rate": nan})
        finished = self.finished
        if finished:
            ep = {k: torch.cat([f[k] for f in finished]) for k in finished[0]}
            s0 = ep["start"] == 0
            out.update({
                "episodes": int(len(ep["subgoals"])),
                "subgoals_reached": float(ep["subgoals"][s0].float().mean()) if s0.any() else float("nan"),
                "subgoals_reached_all": float(ep["subgoals"].float().mean()),
                "success_rate": float(ep["success"].float().mean()),
                "episode_return": float(ep["return"].mean()), "episode_length": float(ep["length"].float().mean()),
                "dropped_rate": float(ep["dropped"].float().mean()), "timeout_rate": float(ep["timeout"].float().mean()),
            })
        self.clear()
        return out
