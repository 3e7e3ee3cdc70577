"""The dense rewards and sparse bonuses of the report's table 2 (scales and stages live in conf/reward_term).

The sparse bonuses are event-driven ("awarded only when a specific stage is completed"): where the
environment supplies ``events['segment_success']`` a bonus pays only on the step its segment is
completed, so a hand that waits inside a threshold for the other hand collects it once, not per step.
"""
from __future__ import annotations

import torch

from demobot.rewards.base import RewardContext, RewardTerm
from demobot.rewards.registry import REWARD_TERM


@REWARD_TERM.register("reach")
class Reach(RewardTerm):
    """r_reach = 1 - tanh(d_h2o / std): palm to its reach target (the env's: the demo's grasp; else the object's centre)."""

    def __init__(self, std: float = 0.3, **kw):
        super().__init__(**kw)
        self.std = std

    def value(self, ctx: RewardContext) -> torch.Tensor:
        return 1 - torch.tanh(ctx.d_h2o() / self.std)


@REWARD_TERM.register("reach_path")
class ReachPath(RewardTerm):
    """r_reach on the way there: 1 - tanh(d / std), d the palm to where the demo's palm is at this step of the
    segment, carried with the object (the env's ``reach_path_target``; the reach target where there is none).
    Why: r_reach pays the palm's distance to the grasp from the segment's first step, so the residual's best is
    the straight line at its clip, and async's right hand crossed it into the handle's side, which falls over
    at a touch (16 of 28 early ends, ``docs/results/gpu_session41/``); the demo's hand comes over the object
    first and down onto it. Beside ``reach`` with reach's stages lacking ``reach``."""

    uses_reach_path = True  # pair_rewards computes the path's target only for a term that says so

    def __init__(self, std: float = 0.1, **kw):
        super().__init__(**kw)
        self.std = std

    def value(self, ctx: RewardContext) -> torch.Tensor:
        return 1 - torch.tanh(ctx.d_h2path() / self.std)


@REWARD_TERM.register("grasp")
class Grasp(RewardTerm):
    """r_grasp = 1 - tanh(d_f2o / std): fingertips to the object's closest surface points."""

    def __init__(self, std: float = 0.05, **kw):
        super().__init__(**kw)
        self.std = std

    def value(self, ctx: RewardContext) -> torch.Tensor:
        return 1 - torch.tanh(ctx.d_f2o() / self.std)


@REWARD_TERM.register("goal")
class Goal(RewardTerm):
    """r_goal = 1 - tanh(d_goal / std): object keypoints to the sub-goal's keypoints."""

    def __init__(self, std: float = 0.1, **kw):
        super().__init__(**kw)
        self.std = std

    def value(self, ctx: RewardContext) -> torch.Tensor:
        return 1 - torch.tanh(ctx.d_goal() / self.std)


@REWARD_TERM.register("goal_relative")
class GoalRelative(RewardTerm):
    """1 - tanh(d / std), d the peg's keypoints to the sub-goal's in the hole object's frame
    (``RewardContext.d_goal_in_partner``), across the peg's axis only with ``lateral``; 0 for pairs that are
    not an assembly's peg. Not in the report.

    The absolute goal term scores each object against its own goal, so a peg 2 mm off its goal beside a base
    6 mm off can be 5.5 mm off the hole's axis, with 1 mm of clearance: sync's 9,182 completes the pre-insert
    so at 1 cm and then comes down on the rim for the insert's whole 5 s (docs/results/gpu_session32/). This
    term scores what the insertion needs, the two parts' relative pose. ``lateral`` (the config's default):
    while the peg is above the hole, the insert's goal is ~4 cm further down its axis and the full distance
    saturates the tanh at std 1 cm whatever the peg's offset across it; the lateral one is the centring.
    ``keypoints`` (the config's [0], the peg's lower end): averaged over all three, the offset is mostly the
    tilt the rim presses the peg to (20-25 deg); the end's offset is what decides whether it goes in (8,762's
    passes within 0.7 mm of the axis at the top face and 6 of 64 insert; 9,182's stays 5.6 mm off).
    """

    def __init__(self, std: float = 0.01, lateral: bool = False, keypoints=None, **kw):
        super().__init__(**kw)
        if std <= 0:
            raise ValueError(f"goal_relative.std must be positive, got {std}")
        if keypoints is not None and (not len(keypoints) or min(int(k) for k in keypoints) < 0):
            raise ValueError(f"goal_relative.keypoints must be null or non-empty keypoint indices, got {keypoints}")
        self.std, self.lateral = float(std), bool(lateral)
        self.keypoints = None if keypoints is None else [int(k) for k in keypoints]

    def value(self, ctx: RewardContext) -> torch.Tensor:
        d = ctx.d_goal_in_partner(self.lateral, self.keypoints)
        if d is None:
            return torch.zeros(ctx.stage.shape, device=ctx.stage.device)
        return 1 - torch.tanh(d / self.std)


def _on_completion(ctx: RewardContext, condition: torch.Tensor) -> torch.Tensor:
    done = ctx.events.get("segment_success")
    return (condition if done is None else condition & done).float()


def _event(ctx: RewardContext, name: str) -> torch.Tensor:
    e = ctx.events.get(name)
    return torch.zeros(ctx.stage.shape, device=ctx.stage.device) if e is None else e.float()


@REWARD_TERM.register("reach_bonus")
class ReachBonus(RewardTerm):
    """B_reach = 1 if d_h2o < delta_reach (in the env it pays on ``segment_success``, so the reach's palm
    orientation, env.delta_reach_rot, gates it too)."""

    def __init__(self, threshold: float = 0.05, **kw):
        super().__init__(**kw)
        self.threshold = threshold

    def value(self, ctx):
        return _on_completion(ctx, ctx.d_h2o() < ctx.thresholds.get("delta_reach", self.threshold))


@REWARD_TERM.register("lift_bonus")
class LiftBonus(RewardTerm):
    """B_lift = 1 if the object's height above the table exceeds delta_lift."""

    def __init__(self, threshold: float = 0.05, **kw):
        super().__init__(**kw)
        self.threshold = threshold

    def value(self, ctx):
        return _on_completion(ctx, ctx.object_height > ctx.thresholds.get("delta_lift", self.threshold))


@REWARD_TERM.register("goal_bonus")
class GoalBonus(RewardTerm):
    """B_goal = 1 if d_goal < delta_goal (annealed by the goal_threshold curriculum)."""

    def __init__(self, threshold: float = 0.02, **kw):
        super().__init__(**kw)
        self.threshold = threshold

    def value(self, ctx):
        return _on_completion(ctx, ctx.d_goal() < ctx.thresholds.get("delta_goal", self.threshold))


@REWARD_TERM.register("sync_bonus")
class SyncBonus(RewardTerm):
    """B_sync = 1 when both hands' goal events fall within a window (the env sets events['sync'])."""

    def value(self, ctx):
        return _event(ctx, "sync")


@REWARD_TERM.register("switch_bonus")
class SwitchBonus(RewardTerm):
    """B_switch = 1 on entering the switch phase (the env sets events['switch'])."""

    def value(self, ctx):
        return _event(ctx, "switch")
