"""Table-2 rewards of the environment: the configured terms summed over the (hand, object) pairs that act.

Each pair of the task gets its own RewardContext (its hand, its object, the world's current sub-goal
for that object) and the reward manager's terms; pairs not acting in a world's segment add nothing.
Bonuses are event-driven: they pay on the step a segment is completed (``events['segment_success']``),
once per acting hand. In a task with an assembly (``task.assembly``: peg, hole) the peg's context also
carries three of the hole object's keypoints, now and at the sub-goal, for terms that score the two parts'
relative pose (``goal_relative``).
"""
from __future__ import annotations

import itertools

import numpy as np
import torch

from demobot.errors import ConfigError
from demobot.rewards.base import RewardContext


def assembly_frame(task, info, device=None) -> tuple[str, str, torch.Tensor] | None:
    """(peg, hole, ids) for a task with an assembly (task.assembly: peg, hole), ids the three of the hole
    object's keypoints that span the largest triangle (its frame for ``RewardContext.d_goal_in_partner``);
    None for a task without one."""
    asm = getattr(task, "assembly", None) or {}
    peg, hole = asm.get("peg"), asm.get("hole")
    if not peg or not hole:
        return None
    local = np.asarray(info.object(hole).keypoints_local, dtype=float)
    best, ids = 0.0, None
    for tri in itertools.combinations(range(len(local)), 3):
        area = 0.5 * np.linalg.norm(np.cross(local[tri[1]] - local[tri[0]], local[tri[2]] - local[tri[0]]))
        if area > best + 1e-12:
            best, ids = area, tri
    if ids is None or best < 1e-6:  # 1e-6 m^2: a triangle of millimetres would make a noisy frame
        raise ConfigError(f"task '{task.task_name}': assembly.hole '{hole}' has no three keypoints that span a "
                          f"frame (an axis-symmetric object's lie on a line)")
    return peg, hole, torch.tensor(ids, dtype=torch.long, device=device)


def pair_context(rd, robot: int, obj: str, goal_keypoints, height, stage, events: dict,
                 thresholds: dict, reach_target=None, surface=None, partner_frame=None,
                 partner_goal_frame=None, reach_path_target=None) -> RewardContext:
    """The reward terms' view of one (hand, object) pair from a :class:`~demobot.envs.readout.Readout`."""
    surface = rd.surface[obj] if surface is None else surface  # None: the whole surface (SubGoals.grasp_surface)
    return RewardContext(hand_pos=rd.palm[:, robot], fingertips=rd.tips[:, robot], object_com=rd.com[obj],
                         object_surface=surface, object_keypoints=rd.kp[obj], goal_keypoints=goal_keypoints,
                         object_height=height, stage=stage, events=events, thresholds=thresholds,
                         reach_target=reach_target, reach_path_target=reach_path_target, partner_frame=partner_frame,
                         partner_goal_frame=partner_goal_frame)


def pair_rewards(env, rd, pq, seg, thresholds: dict, events: dict) -> tuple[torch.Tensor, dict]:
    """Total reward [N] and each term's contribution [N] for worlds in segments ``seg`` [N]."""
    sg = env.subgoals
    stage = env.prior.seg_stage[seg]
    active = sg.active[seg]  # [N, P]
    total = torch.zeros(env.n, device=env.device)
    parts: dict[str, torch.Tensor] = {k: torch.zeros(env.n, device=env.device) for k in env.c.rewards.terms}
    asm = env.assembly_frame
    path = None  # where the demo's palm is now, for a term that scores the way to the grasp (reach_path)
    if env.c.rewards.uses_reach_path:
        path = sg.reach_path_targets(rd, seg, env._clock(), env.cfg.temporal_segments)
    for p, (robot, obj) in enumerate(sg.pairs):
        frames = {}
        if asm is not None and obj == asm[0]:  # the peg's pair: the hole object's frame, now and at the sub-goal
            _, hole, ids = asm
            goal_frame = env.prior.goals[hole][seg][:, ids]
            if sg.hole_goal is not None:  # a goal carried to the hole now is where the demo's is to the demo's hole
                goal_frame = torch.where(sg.hole_goal.on[seg].view(-1, 1, 1), rd.kp[hole][:, ids], goal_frame)
            frames = {"partner_frame": rd.kp[hole][:, ids], "partner_goal_frame": goal_frame}
        ctx = pair_context(rd, robot, obj, pq.goals[obj], pq.height[:, p], stage, events, thresholds,
                           reach_target=pq.reach_target[:, p], surface=sg.grasp_surface(rd, p),
                           reach_path_target=None if path is None else path[:, p], **frames)
        r, terms = env.c.rewards(ctx)
        on = active[:, p].float()
        total += on * r
        for k, v in terms.items():
            parts[k] += on * v
    return total, parts
