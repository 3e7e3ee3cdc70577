"""Sub-goals of the temporal segments (report sec. 3.2, table 2) and the failures that end an episode.

Each (hand, object) pair of the task is a column; a segment acts on some of them. A world completes its
current segment when every active pair meets the segment's stage condition:

    reach           d_h2o < d_h2o of the demo at the segment's keyframe + delta_reach
    grasp_and_lift  the object's lowest keypoint is delta_lift above the table
    goal            d_goal (object keypoints to the keyframe's keypoints) < delta_goal

The reach condition is relative to the demo because the palm frame of a hand sits at its wrist: a
hand around an object is 8-17 cm from the object's centre (measured on the sync demo), so an absolute
5 cm would be a sub-goal the demonstration itself never reaches.
"""
from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import torch

from demobot.envs.prior import MotionPrior
from demobot.envs.readout import Readout
from demobot.tasks.spec import STAGE_TYPES, TaskSpec

REACH, LIFT, GOAL = (STAGE_TYPES.index(s) for s in ("reach", "grasp_and_lift", "goal"))


@dataclass
class PairQuantities:
    d_h2o: torch.Tensor  # [N, P]
    height: torch.Tensor  # [N, P] object's lowest keypoint above the table top
    d_goal: torch.Tensor  # [N, P] to the current segment's sub-goal


class SubGoals:
    def __init__(self, task: TaskSpec, scene, prior: MotionPrior, device):
        info = scene.info
        robots = [r.name for r in info.robots]
        self.pairs = [(robots.index(task.hands[o.name]), o.name) for o in info.objects if task.hands.get(o.name)]
        S, P = prior.num_segments, len(self.pairs)
        active = torch.zeros(S, P, dtype=torch.bool)
        for i, seg in enumerate(task.segments):
            for p, (_, obj) in enumerate(self.pairs):
                active[i, p] = obj in seg.objects
        self.active = active.to(device)  # [S, P]
        # [S, R]: robot r acts in segment i (it handles one of the segment's objects)
        acting = torch.zeros(S, len(robots), dtype=torch.bool)
        for i in range(S):
            for p, (r, _) in enumerate(self.pairs):
                acting[i, r] |= bool(active[i, p])
        self.acting = acting.to(device)
        self.table_top = float(info.table_top)
        self.prior = prior
        self.reach_ref = demo_reach_distances(scene, prior, self.pairs).to(device)  # [S, P]
        goal_h = torch.stack([prior.goals[o][..., 2].min(-1).values for _, o in self.pairs], 1)  # [S, P]
        self.goal_height = (goal_h - self.table_top).to(device)

    def quantities(self, r: Readout, seg: torch.Tensor) -> PairQuantities:
        d_h2o, height, d_goal = [], [], []
        for rob, obj in self.pairs:
            d_h2o.append(torch.linalg.norm(r.palm[:, rob] - r.com[obj], dim=-1))
            height.append(r.kp[obj][..., 2].min(-1).values - self.table_top)
            goal = self.prior.goals[obj][seg]  # [N, K, 3]
            d_goal.append(torch.linalg.norm(r.kp[obj] - goal, dim=-1).mean(-1))
        return PairQuantities(torch.stack(d_h2o, 1), torch.stack(height, 1), torch.stack(d_goal, 1))

    def reached(self, pq: PairQuantities, seg: torch.Tensor, thresholds: dict) -> tuple[torch.Tensor, torch.Tensor]:
        """([N] bool segment completed, [N, P] bool each pair's condition) for worlds in segments ``seg``."""
        stage = self.prior.seg_stage[seg].unsqueeze(1)
        reach = pq.d_h2o < self.reach_ref[seg] + thresholds["delta_reach"]
        lift = pq.height > thresholds["delta_lift"]
        goal = pq.d_goal < thresholds["delta_goal"]
        cond = torch.where(stage == REACH, reach, torch.where(stage == LIFT, lift, goal))
        active = self.active[seg]
        return (cond | ~active).all(1), cond & active

    def dropped(self, pq: PairQuantities, seg: torch.Tensor, drop_height: float, lift_margin: float = 0.03) -> torch.Tensor:
        """[N] bool: in a goal segment whose sub-goal holds an object in the air, that object is on the table."""
        in_air = self.goal_height[seg] > drop_height + lift_margin
        is_goal = (self.prior.seg_stage[seg] == GOAL).unsqueeze(1)
        return (is_goal & in_air & self.active[seg] & (pq.height < drop_height)).any(1)


def demo_reach_distances(scene, prior: MotionPrior, pairs) -> torch.Tensor:
    """[S, P] palm-to-object-centre distance of the demo at each segment's keyframe (kinematics only)."""
    m, info = scene.model, scene.info
    d = mujoco.MjData(m)
    objects = {o.name: o for o in info.objects}
    poses = prior.object_poses
    out = torch.zeros(prior.num_segments, len(pairs))
    for i in range(prior.num_segments):
        f = int(prior.seg_end[i])
        d.qpos[:] = info.posture_qpos(prior.q[f].double().cpu().numpy(), {n: T[f] for n, T in poses.items()})
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        for p, (r, obj) in enumerate(pairs):
            out[i, p] = float(np.linalg.norm(d.xpos[info.robots[r].palm_body] - d.xipos[objects[obj].body]))
    return out

