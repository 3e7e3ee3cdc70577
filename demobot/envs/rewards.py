"""Table-2 rewards of the environment: the configured terms summed over the (hand, object) pairs that act.

Each pair of the task gets its own RewardContext (its hand, its object, the world's current sub-goal
for that object) and the reward manager's terms; pairs not acting in a world's segment add nothing.
Bonuses are event-driven: they pay on the step a segment is completed (``events['segment_success']``),
once per acting hand.
"""
from __future__ import annotations

import torch

from demobot.rewards.base import RewardContext


def pair_context(rd, robot: int, obj: str, goal_keypoints, height, stage, events: dict,
                 thresholds: dict, reach_target=None, surface=None) -> RewardContext:
    """The reward terms' view of one (hand, object) pair from a :class:`~demobot.envs.readout.Readout`."""
    surface = rd.surface[obj] if surface is None else surface  # None: the whole surface (SubGoals.grasp_surface)
    return RewardContext(hand_pos=rd.palm[:, robot], fingertips=rd.tips[:, robot], object_com=rd.com[obj],
                         object_surface=surface, object_keypoints=rd.kp[obj], goal_keypoints=goal_keypoints,
                         object_height=height, stage=stage, events=events, thresholds=thresholds,
                         reach_target=reach_target)


def pair_rewards(env, rd, pq, seg, thresholds: dict, events: dict) -> tuple[torch.Tensor, dict]:
    """Total reward [N] and each term's contribution [N] for worlds in segments ``seg`` [N]."""
    sg = env.subgoals
    stage = env.prior.seg_stage[seg]
    active = sg.active[seg]  # [N, P]
    total = torch.zeros(env.n, device=env.device)
    parts: dict[str, torch.Tensor] = {k: torch.zeros(env.n, device=env.device) for k in env.c.rewards.terms}
    for p, (robot, obj) in enumerate(sg.pairs):
        ctx = pair_context(rd, robot, obj, env.prior.goals[obj][seg], pq.height[:, p], stage, events, thresholds,
                           reach_target=pq.reach_target[:, p], surface=sg.grasp_surface(rd, p))
        r, terms = env.c.rewards(ctx)
        on = active[:, p].float()
        total += on * r
        for k, v in terms.items():
            parts[k] += on * v
    return total, parts
