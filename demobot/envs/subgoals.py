"""Sub-goals of the temporal segments (report sec. 3.2, table 2) and the failures that end an episode.

Each (hand, object) pair of the task is a column; a segment acts on some of them. A world completes its
current segment when every active pair meets the segment's stage condition:

    reach           d_h2o < delta_reach: the palm within delta_reach of where the demo's palm is at the
                    segment's keyframe, carried with the object (the reach target), and turned within
                    delta_reach_rot of the demo's palm there (env.delta_reach_rot; None: position only)
    grasp_and_lift  the object's lowest keypoint is delta_lift above the table
    goal            d_goal (object keypoints to the keyframe's keypoints) < delta_goal

The reach target is the demo's because the palm frame of a hand sits at its wrist: a hand around an
object is 8-17 cm from the object's centre (measured on the sync demo), so the distance to the centre
says little about where the hand is. Session 6's condition, that distance within 5 cm of the demo's,
is met anywhere on a sphere around the object: a trained policy met it 0.08 s into the episode by
swinging the arm, with the hand nowhere near the grasp (docs/results/learning_log.md, session 7). The
target moves with the object's position, and with its rotation unless the object is axis-symmetric
(any turn about a peg's axis gives the same grasp, and the open-loop prior keeps the demo's).

The palm's orientation is part of the reach because the wrist point alone was met with the hand turned
away: run S (docs/results/sync_reach_rot_session23/) completed 30 of 32 randomized reaches 0.76 s into
the ~4-s segment with the right palm turned 31 deg (median) from the demo's and the left 20 (the prior
alone arrives 6 and 4 deg off), and in the lift that followed its right hand never touched the peg.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import mujoco
import numpy as np
import torch

from demobot.envs.prior import MotionPrior
from demobot.envs.readout import Readout
from demobot.errors import ConfigError
from demobot.tasks.spec import STAGE_TYPES, TaskSpec
from demobot.utils.frames import from_frame, in_frame
from demobot.utils.rotations import quat_apply, quat_mul

REACH, LIFT, GOAL = (STAGE_TYPES.index(s) for s in ("reach", "grasp_and_lift", "goal"))


@dataclass
class PairQuantities:
    d_h2o: torch.Tensor  # [N, P] palm to the reach target
    rot_h2o: torch.Tensor  # [N, P] rad: the palm's turn away from the demo's at the reach keyframe
    reach_target: torch.Tensor  # [N, P, 3] world
    height: torch.Tensor  # [N, P] object's lowest keypoint above the table top
    d_goal: torch.Tensor  # [N, P] to the current segment's sub-goal
    goals: dict  # object -> [N, K, 3] world: the current segment's sub-goal keypoints (SubGoals.goal_keypoints)


class HoleGoal(NamedTuple):
    """env.assembly_goal=hole: the peg whose goal is carried with the hole object, that object, its three frame
    keypoints (``assembly_frame``'s ids) and ``on`` [S] bool, the segments from task.assembly.from on."""
    peg: str
    hole: str
    ids: torch.Tensor
    on: torch.Tensor


class SubGoals:
    def __init__(self, task: TaskSpec, scene, prior: MotionPrior, device, grasp_region: float | None = None,
                 hole_frame: tuple | None = None, twist_free: list | None = None):
        """``hole_frame``: (peg, hole, ids) of ``assembly_frame`` to carry the peg's goal with the hole object
        (env.assembly_goal=hole); None: every goal is the demo's keypoints. ``twist_free``: names of axis-symmetric
        objects whose reach rotation ignores the palm's twist about the object's axis (env.reach_twist_free)."""
        info = scene.info
        robots = [r.name for r in info.robots]
        self.pairs = [(robots.index(task.hands[o.name]), o.name) for o in info.objects if task.hands.get(o.name)]
        S, P = prior.num_segments, len(self.pairs)
        active = torch.zeros(S, P, dtype=torch.bool)
        for i, seg in enumerate(task.segments):
            for p, (_, obj) in enumerate(self.pairs):
                active[i, p] = obj in seg.objects
        self.active = active.to(device)  # [S, P]
        # made once: indexing with a Python list is a host-to-device copy, which a CUDA graph cannot hold
        self.pair_robots = torch.tensor([r for r, _ in self.pairs], dtype=torch.long, device=device)
        # [S, R]: robot r acts in segment i (it handles one of the segment's objects)
        acting = torch.zeros(S, len(robots), dtype=torch.bool)
        for i in range(S):
            for p, (r, _) in enumerate(self.pairs):
                acting[i, r] |= bool(active[i, p])
        self.acting = acting.to(device)
        self.table_top = float(info.table_top)
        self.prior = prior
        stage = prior.seg_stage.cpu()
        moved = torch.cumsum((active & (stage != REACH)[:, None]).long(), 0) > 0  # [S, P] moved by segment i's end
        untouched = torch.cat([torch.ones(1, P, dtype=torch.bool), ~moved[:-1]])  # [S, P] not moved before i
        # at segment i's keyframe (its end) an object that segment i moved is where the demo has it then: a lift's
        # target taken from the object's initial pose put the palm the demo's lift height (10 cm on sync) above
        # the grasp wherever the object was, and r_reach pulled the hand off the object (learning_log session 24).
        # [T, P, 3] the demo's palm at every frame in its object's frame (world axes if axis-symmetric): the
        # reach_path reward's target (reach_path_targets); at the keyframes, [S, P, 3] and [S, P, 4], the reach target
        path, path_quat = demo_palm_path(scene, prior, self.pairs, ~moved)
        keyframe = prior.seg_end.cpu()
        self.reach_offset, self.reach_quat = path[keyframe].to(device), path_quat[keyframe].to(device)
        self.palm_path = path.to(device)
        self.symmetric = [info.object(o).axis_symmetric for _, o in self.pairs]
        self.twist_free = _twist_free(twist_free, self.pairs, self.symmetric)
        # [P] indices into each pair's object surface points that r_grasp measures to (env.grasp_region);
        # None: all of them
        self.grasp_points = [None if ix is None else torch.as_tensor(ix, dtype=torch.long, device=device) for ix in
                             demo_grasp_points(scene, prior, self.pairs, untouched, stage, active, grasp_region)]
        goal_h = torch.stack([prior.goals[o][..., 2].min(-1).values for _, o in self.pairs], 1)  # [S, P]
        self.goal_height = (goal_h - self.table_top).to(device)
        self.hole_goal = None if hole_frame is None else _hole_goal(task, hole_frame, prior.num_segments, device)

    def goal_keypoints(self, r: Readout, seg: torch.Tensor, obj: str) -> torch.Tensor:
        """[N, K, 3] world: ``obj``'s sub-goal keypoints in segments ``seg``, the demo's at the keyframe; with
        env.assembly_goal=hole the peg's from the assembly's first segment on are the demo's relative to the
        hole object, carried to where the hole object is now."""
        goal = self.prior.goals[obj][seg]
        if self.hole_goal is None or obj != self.hole_goal.peg:
            return goal
        _, hole, ids, on = self.hole_goal
        carried = from_frame(in_frame(goal, self.prior.goals[hole][seg][:, ids]), r.kp[hole][:, ids])
        return torch.where(on[seg].view(-1, 1, 1), carried, goal)

    def reach_targets(self, r: Readout, seg: torch.Tensor) -> torch.Tensor:
        """[N, P, 3] world: each pair's reach target in segments ``seg`` (its offset carried with the object)."""
        return self._carried(r, self.reach_offset[seg])

    def reach_path_targets(self, r: Readout, seg: torch.Tensor, t: torch.Tensor, segmented: bool = True) -> torch.Tensor:
        """[N, P, 3] world: where the demo's palm is ``t`` [N] s into segments ``seg`` (into the episode if not
        ``segmented``; its frame held at the segment's keyframe once the demo's time there is over), carried with
        each pair's object as the reach target is: the way the person's hand came to the object, moved to where
        the object is now."""
        f = t * self.prior.fps + (self.prior.seg_start[seg].float() if segmented else 0.0)
        frame = torch.minimum(f.round().long(), self.prior.seg_end[seg])  # [N]
        return self._carried(r, self.palm_path[frame])

    def _carried(self, r: Readout, offsets: torch.Tensor) -> torch.Tensor:
        """[N, P, 3] world: each pair's ``offsets`` [N, P, 3] from its object's origin (in the object's frame, world
        axes for an axis-symmetric object) carried to where the object is now."""
        target = []
        for p, (_, obj) in enumerate(self.pairs):
            offset = offsets[:, p]  # [N, 3]
            if not self.symmetric[p]:
                offset = quat_apply(r.quat[obj], offset)
            target.append(r.pos[obj] + offset)
        return torch.stack(target, 1)

    def reach_rotation_errors(self, r: Readout, seg: torch.Tensor) -> torch.Tensor:
        """[N, P] rad: each pair's palm orientation to the demo's at the keyframe of segments ``seg`` (in
        the object's frame; in world axes for an axis-symmetric object, as the reach target)."""
        palm = r.palm_quat.index_select(1, self.pair_robots)  # [N, P, 4]
        err = []
        for p, (_, obj) in enumerate(self.pairs):
            target = self.reach_quat[seg, p]  # [N, 4]
            if not self.symmetric[p]:
                target = quat_mul(r.quat[obj], target)
            if self.twist_free[p]:
                # the angle between the object's axis seen from the palm and seen from the target orientation: the
                # rotation left once any turn about that axis is taken out (the keypoints lie on the axis)
                axis = torch.nn.functional.normalize(r.kp[obj][:, -1] - r.kp[obj][:, 0], dim=-1)  # [N, 3] world
                seen = quat_apply(_conj(palm[:, p]), axis)
                wanted = quat_apply(_conj(target), axis)
                err.append(torch.arccos((seen * wanted).sum(-1).clamp(-1.0, 1.0)))
                continue
            err.append(2 * torch.arccos((palm[:, p] * target).sum(-1).abs().clamp(max=1.0)))
        return torch.stack(err, 1)

    def grasp_surface(self, r: Readout, p: int) -> torch.Tensor:
        """[N, Q, 3] world: the surface points of pair ``p``'s object that r_grasp's fingertips are measured to."""
        surface, ix = r.surface[self.pairs[p][1]], self.grasp_points[p]
        return surface if ix is None else surface.index_select(1, ix)

    def palms(self, r: Readout) -> torch.Tensor:
        """[N, P, 3] world: the palm of each pair's hand."""
        return r.palm.index_select(1, self.pair_robots)

    def quantities(self, r: Readout, seg: torch.Tensor) -> PairQuantities:
        target = self.reach_targets(r, seg)
        d_h2o = torch.linalg.norm(self.palms(r) - target, dim=-1)
        height, d_goal, goals = [], [], {}
        for _, obj in self.pairs:
            height.append(r.kp[obj][..., 2].min(-1).values - self.table_top)
            goals[obj] = self.goal_keypoints(r, seg, obj)  # [N, K, 3]
            d_goal.append(torch.linalg.norm(r.kp[obj] - goals[obj], dim=-1).mean(-1))
        return PairQuantities(d_h2o, self.reach_rotation_errors(r, seg), target, torch.stack(height, 1),
                              torch.stack(d_goal, 1), goals)

    def reached(self, pq: PairQuantities, seg: torch.Tensor, thresholds: dict) -> tuple[torch.Tensor, torch.Tensor]:
        """([N] bool segment completed, [N, P] bool each pair's condition) for worlds in segments ``seg``."""
        stage = self.prior.seg_stage[seg].unsqueeze(1)
        th = {k: v.unsqueeze(1) if torch.is_tensor(v) else v for k, v in thresholds.items()}  # [N] -> [N, 1]
        reach = pq.d_h2o < th["delta_reach"]
        if th.get("delta_reach_rot") is not None:  # absent: the palm's position alone
            reach = reach & (pq.rot_h2o < th["delta_reach_rot"])
        lift = pq.height > th["delta_lift"]
        goal = pq.d_goal < th["delta_goal"]
        cond = torch.where(stage == REACH, reach, torch.where(stage == LIFT, lift, goal)) & self.active[seg]
        return self.completed(cond, seg), cond

    def completed(self, hit: torch.Tensor, seg: torch.Tensor) -> torch.Tensor:
        """[N] bool: every pair acting in segments ``seg`` meets its condition (``hit`` [N, P])."""
        return (hit | ~self.active[seg]).all(1)

    def in_air(self, drop_height: float, lift_margin: float = 0.03) -> torch.Tensor:
        """[S, P] bool: segment i's sub-goal (its keyframe) has pair p's object in the air."""
        return self.goal_height > drop_height + lift_margin

    def dropped(self, pq: PairQuantities, seg: torch.Tensor, drop_height: float, lift_margin: float = 0.03) -> torch.Tensor:
        """[N] bool: in a goal segment whose sub-goal holds an object in the air, that object is on the table."""
        in_air = self.in_air(drop_height, lift_margin)[seg]
        is_goal = (self.prior.seg_stage[seg] == GOAL).unsqueeze(1)
        return (is_goal & in_air & self.active[seg] & (pq.height < drop_height)).any(1)


def per_world_thresholds(thresholds: dict, seg: torch.Tensor, labels: list[str]) -> dict:
    """The thresholds each world's segment asks for: a ``<key>@<label>`` entry (a curriculum with ``segments``)
    replaces ``<key>`` as a [N] tensor where ``seg`` is that segment; the other keys stay numbers. A segment
    entry whose key is off (env.delta_reach_rot=null) is dropped with it."""
    out = {k: v for k, v in thresholds.items() if "@" not in k}
    for k, v in thresholds.items():
        if "@" not in k:
            continue
        key, label = k.split("@", 1)
        if out.get(key) is None:
            continue
        base = out[key] if torch.is_tensor(out[key]) else torch.full(seg.shape, float(out[key]), device=seg.device)
        out[key] = torch.where(seg == labels.index(label), float(v), base)
    return out


def _pose_demo_keyframe(scene, d, prior: MotionPrior, frame: int) -> None:
    """``d`` at the demo's posture of ``frame`` (robot joints and the demo's object poses), kinematics only."""
    q = prior.q[frame].double().cpu().numpy()
    d.qpos[:] = scene.info.posture_qpos(q, {n: T[frame] for n, T in prior.object_poses.items()})
    mujoco.mj_kinematics(scene.model, d)


def _conj(q: torch.Tensor) -> torch.Tensor:
    """The conjugate of unit quaternions ``q`` [..., 4] wxyz (their inverse rotation)."""
    return q * q.new_tensor([1.0, -1.0, -1.0, -1.0])


def _twist_free(names: list | None, pairs, symmetric: list[bool]) -> list[bool]:
    """[P] bool: env.reach_twist_free's objects among the pairs; a name that is no pair's object, or one that is not
    axis-symmetric, is a config error."""
    if names is None:
        return [False] * len(pairs)
    objects = [o for _, o in pairs]
    if isinstance(names, str) or any(n not in objects for n in names):
        raise ConfigError(f"env.reach_twist_free: {names!r} not a list of the task's handled objects {objects}")
    bad = [n for n in names if not symmetric[objects.index(n)]]
    if bad:
        raise ConfigError(f"env.reach_twist_free: {bad} not axis-symmetric (the twist about an axis needs one)")
    return [o in names for o in objects]


def _object_pose(d, o, untouched: bool) -> tuple[np.ndarray, np.ndarray]:
    """(position [3], rotation [3, 3]) of object ``o`` in ``d``; an ``untouched`` object stands at the scene's
    initial pose, which is exact, while the demo's estimate of it is off by the object estimator's error."""
    pos, rot = d.xpos[o.body].copy(), d.xmat[o.body].reshape(3, 3).copy()
    if untouched:
        pos = np.asarray(o.init_pos, float)
        mujoco.mju_quat2Mat(rot.reshape(9), np.asarray(o.init_quat, float))
    return pos, rot


def demo_palm_path(scene, prior: MotionPrior, pairs, untouched: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """([T, P, 3], [T, P, 4] wxyz) the demo's palm at every frame relative to its object's origin, and its
    orientation (kinematics only): in the object's frame, or in world axes for an axis-symmetric object. At the
    keyframes (``prior.seg_end``) these are the reach targets.

    ``untouched`` [S, P]: the object has not been moved by segment i's keyframe, so in segment i's frames it stands
    at its initial pose of the scene, which the offset is taken from: the demo's estimate of it is off by the
    object estimator's error, largest where the closing hand occludes it (23 mm on single_one_step's peg, more
    than delta_reach), while the prior's hand went where the person's went.
    """
    info = scene.info
    d = mujoco.MjData(scene.model)
    T = prior.q.shape[0]
    out, quat = torch.zeros(T, len(pairs), 3), torch.zeros(T, len(pairs), 4)
    seg_of = torch.bucketize(torch.arange(T), prior.seg_end.cpu()).clamp(max=prior.num_segments - 1)  # [T]
    q = np.zeros(4)
    for f in range(T):
        _pose_demo_keyframe(scene, d, prior, f)
        for p, (r, obj) in enumerate(pairs):
            o = info.object(obj)
            pos, rot = _object_pose(d, o, bool(untouched[seg_of[f], p]))
            palm = info.robots[r].palm_body
            offset, palm_rot = d.xpos[palm] - pos, d.xmat[palm].reshape(3, 3)
            if not o.axis_symmetric:
                offset, palm_rot = rot.T @ offset, rot.T @ palm_rot
            mujoco.mju_mat2Quat(q, np.ascontiguousarray(palm_rot).reshape(9))
            out[f, p], quat[f, p] = torch.as_tensor(offset), torch.as_tensor(q)
    return out, quat


def demo_grasp_points(scene, prior: MotionPrior, pairs, untouched: torch.Tensor, stage: torch.Tensor,
                      active: torch.Tensor, radius: float | None) -> list[np.ndarray | None]:
    """Per pair, the indices of its object's sampled surface points within ``radius`` of one of the demo
    hand's fingertips at the grasp (the keyframe that opens the pair's first grasp-and-lift segment);
    None (the whole surface) where ``radius`` is None, the pair never lifts, or no point is that close.

    r_grasp (table 2) measures each fingertip to the object's closest surface point, wherever it is: on
    sync the policy met it with three fingertips resting on the base's bar while the thumb pushed the
    block, and never lifted it (docs/results/learning_log.md, session 15). Measured to the part of the
    object the person held (the post), the same reward asks for that grasp.
    """
    info = scene.info
    out: list[np.ndarray | None] = [None] * len(pairs)
    if radius is None:
        return out
    d = mujoco.MjData(scene.model)
    for p, (r, obj) in enumerate(pairs):
        lifts = [i for i in range(1, prior.num_segments) if active[i, p] and int(stage[i]) == LIFT]
        if not lifts:
            continue
        i = lifts[0]
        _pose_demo_keyframe(scene, d, prior, int(prior.seg_end[i - 1]))
        o = info.object(obj)
        pos, rot = _object_pose(d, o, bool(untouched[i, p]))
        tips = (d.xpos[list(info.robots[r].fingertip_bodies)] - pos) @ rot  # object frame
        near = np.linalg.norm(o.surface_points[:, None] - tips[None], axis=-1).min(1) < radius
        if near.any():
            out[p] = np.flatnonzero(near)
    return out


def _hole_goal(task: TaskSpec, hole_frame: tuple, num_segments: int, device) -> HoleGoal:
    """The HoleGoal of ``hole_frame`` (assembly_frame's peg, hole, ids): on from task.assembly.from on."""
    start = task.assembly.get("from")
    labels = [s.label for s in task.segments]
    if start not in labels:
        raise ConfigError(f"env.assembly_goal=hole: task '{task.task_name}' needs task.assembly.from, one of "
                          f"{labels}, got {start!r}")
    return HoleGoal(*hole_frame, torch.arange(num_segments, device=device) >= labels.index(start))
