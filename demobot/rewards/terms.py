"""The dense rewards and sparse bonuses of the report's table 2 (scales and stages live in conf/reward_term)."""
from __future__ import annotations

import torch

from demobot.rewards.base import RewardContext, RewardTerm
from demobot.rewards.registry import REWARD_TERM


@REWARD_TERM.register("reach")
class Reach(RewardTerm):
    """r_reach = 1 - tanh(d_h2o / std): palm to object centre of mass."""

    def __init__(self, std: float = 0.3, **kw):
        super().__init__(**kw)
        self.std = std

    def value(self, ctx: RewardContext) -> torch.Tensor:
        return 1 - torch.tanh(ctx.d_h2o() / self.std)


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


@REWARD_TERM.register("reach_bonus")
class ReachBonus(RewardTerm):
    """B_reach = 1 if d_h2o < delta_reach."""

    def __init__(self, threshold: float = 0.05, **kw):
        super().__init__(**kw)
        self.threshold = threshold

    def value(self, ctx):
        return (ctx.d_h2o() < ctx.thresholds.get("delta_reach", self.threshold)).float()


@REWARD_TERM.register("lift_bonus")
class LiftBonus(RewardTerm):
    """B_lift = 1 if the object's height above the table exceeds delta_lift."""

    def __init__(self, threshold: float = 0.05, **kw):
        super().__init__(**kw)
        self.threshold = threshold

    def value(self, ctx):
        return (ctx.object_height > ctx.thresholds.get("delta_lift", self.threshold)).float()


@REWARD_TERM.register("goal_bonus")
class GoalBonus(RewardTerm):
    """B_goal = 1 if d_goal < delta_goal (annealed by the goal_threshold curriculum)."""

    def __init__(self, threshold: float = 0.02, **kw):
        super().__init__(**kw)
        self.threshold = threshold

    def value(self, ctx):
        return (ctx.d_goal() < ctx.thresholds.get("delta_goal", self.threshold)).float()


@REWARD_TERM.register("sync_bonus")
class SyncBonus(RewardTerm):
    """B_sync = 1 when both hands' goal events fall within a window (the env sets events['sync'])."""

    def value(self, ctx):
        return ctx.events["sync"].float()


@REWARD_TERM.register("switch_bonus")
class SwitchBonus(RewardTerm):
    """B_switch = 1 on entering the switch phase (the env sets events['switch'])."""

    def value(self, ctx):
        return ctx.events["switch"].float()
