"""Example third-party plug-in: a dense lifting reward, registered exactly as a user's own would be.

    r_lift_progress = clip(object_height / height, 0, 1)

Select it next to the built-in terms from the command line (its config lives in plugins/conf):

    python -m demobot +task=sync plugins.modules=[plugins.lift_progress] +reward_term=lift_progress
"""
import torch

from demobot.rewards.base import RewardContext, RewardTerm
from demobot.rewards.registry import REWARD_TERM


@REWARD_TERM.register("lift_progress")
class LiftProgress(RewardTerm):
    def __init__(self, height: float = 0.10, **kw):
        super().__init__(**kw)
        if height <= 0:
            raise ValueError(f"lift_progress.height must be positive, got {height}")
        self.height = float(height)

    def value(self, ctx: RewardContext) -> torch.Tensor:
        return (ctx.object_height / self.height).clamp(0.0, 1.0)
