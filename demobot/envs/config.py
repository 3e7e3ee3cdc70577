"""Settings of the residual-RL environment (conf/config.yaml ``env:`` and ``method:``)."""
from __future__ import annotations

from dataclasses import dataclass, fields

from demobot.errors import ConfigError


@dataclass
class EnvConfig:
    decimation: int = 4  # physics substeps per control step (0.005 s physics -> 50 Hz control)
    segment_timeout: float = 2.0  # a segment fails after this many times its demo duration ...
    timeout_pad_s: float = 1.0  # ... plus this many seconds
    # a segment's timeout ends the episode as terminated (no bootstrap): the phase observes the time in the
    # segment, so the timeout is part of the task; false: truncated, valued as if the episode went on
    timeout_terminal: bool = True
    delta_reach: float = 0.01  # m: the palm this close to the demo's palm at the reach keyframe, carried with the object
    # rad: ... and turned this close to the demo palm's orientation there; None: the position alone (a wrist
    # in place with the hand turned away met it: learning_log session 23)
    delta_reach_rot: float | None = 0.26
    # a reach sub-goal counts only once its segment's clock is past this fraction of the demo's reach: a reach
    # met seconds before the prior arrives needs an arm residual as large as the way left, which the switch
    # to the next segment's prior then throws the hand by (learning_log session 24); 0: at any time (the report's)
    reach_min_phase: float = 0.0
    # the same for a goal sub-goal, a fraction of its segment's demo duration: sync's 9,781 met the pre-insert
    # 0.2 s into the demo's 2 s, and the prior's restart at the insert's first frame jumped the right wrist
    # 0.23 rad and the fingers 0.14, which turned the peg ~18 deg in the grasp (docs/results/gpu_session36/)
    goal_min_phase: float = 0.0
    delta_lift: float = 0.05  # m of the object's lowest keypoint above the table
    # s the object must stay delta_lift up before grasp_and_lift counts as met; 0: the report's instant
    # condition, which an object tossed past 5 cm met at the toss's top (4 of 21 sync align starts, learning_log session 20)
    lift_hold_s: float = 0.0
    # s a goal condition (d_goal < delta_goal) must hold before the goal sub-goal counts; 0: the report's instant
    # condition, which sync's 9,697 met with the peg passing its pre-insert goal at ~0.7 m/s: stopped at the
    # insert's start it pivoted ~20 deg in the grasp (docs/results/gpu_session36/); a keyframe is a pose at rest
    goal_hold_s: float = 0.0
    delta_goal: float = 0.02  # m mean keypoint distance; the goal_threshold curriculum overrides it
    drop_height: float = 0.01  # m: an object this low during an in-air goal segment was dropped
    fall_height: float = 0.10  # m below the table top: the object left the table
    topple_drop: float | None = 0.03  # m: an object whose highest keypoint sank this far below where it stood
    # at the episode's start, before a goal segment, was knocked over (a failure); None: not checked
    # rad/s or m/s: a world with any |qvel| component past this is a fault, reset like NaN (its reward 0, its
    # observation never acted on, so never in the normaliser's statistics); None: not checked. Why: on rigid
    # objects (physics.object_solref) single_one_step's GPU run had ppo/kl_before_update at 0.4-7.8 (the normaliser's
    # update alone moved the policy) and explained variance at -46 in the iterations its inserts came, then lost
    # them (docs/results/gpu_session41/); CPU draws of its policies reach ~64 rad/s (a peg spun in the grasp)
    max_qvel: float | None = 500.0
    # m: r_grasp measures to the object's surface within this of the demo's fingertips at the grasp (the part
    # the person held); None: the whole surface (table 2)
    grasp_region: float | None = None
    # where an assembly's peg (task.assembly) is judged from its `from` segment on: "world", at the demo's
    # keypoints as they are (the report's sub-goal); "hole", at the demo's keypoints relative to the hole object
    # carried to where that object is now. The demo's peg is coaxial with the demo's *estimated* hole
    # (pose_refiner=peg_hole), so with the hole elsewhere (single_one_step's fixed base: 2.8 mm off in the
    # estimate) the world goal is 1.7-2.4 mm off the real hole's axis, as much as delta_goal's final 2 mm
    # (docs/results/gpu_session40/); the goal's keypoints observed and rewarded are the same ones
    assembly_goal: str = "world"
    # s over which a_demo blends, after a sub-goal is met, from where the prior stood at that moment into the new
    # segment's demo (the offset fades linearly); None: it restarts at the segment's first frame at once (the
    # report's), a jump that throws a hand a reach met early left behind (learning_log session 24)
    switch_blend_s: float | None = None
    # the segment labels whose switch in blends (e.g. [insert]); None: every switch. The insert's alone: sync's
    # pre-insert completes 0.12 s into its segment and the right arm's a_demo then jumps 0.23 rad, which tilts the
    # peg on the rim (docs/results/gpu_session34/); a policy trained with the other jumps keeps them
    switch_blend_into: list | None = None
    # rad added to the flexion joints' targets of each hand in the goal segments where it carries its object
    # (in the air at the segment's start or end, so a release on the table is left alone): a position-controlled
    # hand presses an object only as hard as its target lies inside it, and the prior's 3.4-mm squeeze
    # (retargeter.contact.offset) that lifts sync's peg let go of it in the align's carry in 14 of 16 worlds with
    # the arm on the demo; 0.15 held it in 16 of 16 (session 26, docs/results/sync_align_session26/);
    # None: the prior's targets as they are (the report's)
    hold_squeeze: float | None = None
    # false: a robot whose part of the task is over (it acts in no later segment: async's left arm once the base is
    # released) gets no residual, so it follows the prior alone. Async's 292 knocks the handle over in 17 of 31
    # randomized trials of its reach, 6 by the left hand leaving the base; with this false, 8, 2 by the left hand
    # (docs/results/async_cpu_session35/). True: every robot's residual throughout (the report's)
    finished_robot_residual: bool = True
    # false: a robot whose part has not begun yet (it acts in no segment up to now: async's right arm during the
    # base's part) gets no residual, so it stands on the prior until its first segment. Async's 814 knocks the
    # handle over in 13 of 25 randomized trials of its reach, 9 first touched by the right hand, 6 of those 0.10-0.12 s
    # into the reach: the residual had taken the hand next to the handle while it had nothing to do
    # (docs/results/gpu_session39/). True: every robot's residual throughout (the report's)
    waiting_robot_residual: bool = True
    # segment labels (e.g. [insert]) where every arm follows the prior alone (its residual zeroed; the hands keep
    # theirs); None: the residual throughout (the report's). single_one_step's base is fixed, so the open-loop prior
    # takes the peg to the hole: with 526's arm residual zeroed in the insert its mean got 23 of 33 randomized inserts
    # under 4 cm and 17 with the peg's end within 2 mm of the hole's axis, with the residual 0 (on the rim, 24 mm off;
    # docs/results/single_insert_session42/). Where the hole moves (sync, async) the prior does not know where it is
    arm_on_prior: list | None = None
    # object names (axis-symmetric ones) whose reach checks the palm's orientation without its twist about the
    # object's axis (delta_reach_rot, and the reach bonus it gates); None: the full rotation (the report's). An
    # upright peg is grasped alike from any side, and 526's reach failed in 29 of 64 randomized CPU trials, 9 of
    # them reachable within the residual's clip only without the twist (docs/results/single_reach_session43/).
    # Not for async's handle: its cross bar is not symmetric, though its keypoints lie on the shaft
    reach_twist_free: list | None = None
    sync_window_s: float = 0.5  # B_sync: both hands' goal events this close in time
    velocity_feedforward: bool = True  # qd_des = the demo's velocity (actuator model eq.); false: qd_des = 0
    cuda_graph: bool = False  # each step and masked reset replayed as one CUDA graph (CUDA only; step_graph.py)
    # method (ablation switches)
    motion_prior: bool = True
    residual_clip: float | None = 0.25
    temporal_segments: bool = True

    @classmethod
    def from_dicts(cls, env: dict, method: dict) -> "EnvConfig":
        known = {f.name for f in fields(cls)}
        merged = {**(env or {}), **(method or {})}
        unknown = sorted(set(merged) - known)
        if unknown:
            raise ConfigError(f"env/method: unknown setting(s) {unknown}; known: {sorted(known)}")
        cfg = cls(**merged)
        if cfg.decimation < 1:
            raise ConfigError(f"env.decimation must be >= 1, got {cfg.decimation}")
        for name in ("lift_hold_s", "goal_hold_s"):
            if getattr(cfg, name) < 0:
                raise ConfigError(f"env.{name} must be >= 0, got {getattr(cfg, name)}")
        if cfg.topple_drop is not None and cfg.topple_drop <= 0:
            raise ConfigError(f"env.topple_drop must be positive or null, got {cfg.topple_drop}")
        if cfg.max_qvel is not None and cfg.max_qvel <= 0:
            raise ConfigError(f"env.max_qvel must be positive or null, got {cfg.max_qvel}")
        if cfg.delta_reach_rot is not None and cfg.delta_reach_rot <= 0:
            raise ConfigError(f"env.delta_reach_rot must be positive or null, got {cfg.delta_reach_rot}")
        for name in ("reach_min_phase", "goal_min_phase"):
            if not 0.0 <= getattr(cfg, name) <= 1.0:
                raise ConfigError(f"env.{name} must be in [0, 1], got {getattr(cfg, name)}")
        if cfg.switch_blend_s is not None and cfg.switch_blend_s <= 0:
            raise ConfigError(f"env.switch_blend_s must be positive or null, got {cfg.switch_blend_s}")
        if cfg.switch_blend_into is not None and (cfg.switch_blend_s is None or isinstance(cfg.switch_blend_into, str)):
            raise ConfigError("env.switch_blend_into needs env.switch_blend_s and a list of segment labels, got "
                              f"{cfg.switch_blend_into!r} with switch_blend_s={cfg.switch_blend_s}")
        if cfg.hold_squeeze is not None and cfg.hold_squeeze <= 0:
            raise ConfigError(f"env.hold_squeeze must be positive or null, got {cfg.hold_squeeze}")
        if cfg.assembly_goal not in ("world", "hole"):
            raise ConfigError(f"env.assembly_goal must be 'world' or 'hole', got {cfg.assembly_goal!r}")
        if cfg.grasp_region is not None and cfg.grasp_region <= 0:
            raise ConfigError(f"env.grasp_region must be positive or null, got {cfg.grasp_region}")
        if cfg.residual_clip is not None and cfg.residual_clip <= 0:
            raise ConfigError(f"method.residual_clip must be positive or null, got {cfg.residual_clip}")
        return cfg
