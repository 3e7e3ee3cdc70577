"""Registry ``reward_term``.

Contract: built from its config (``name``, ``scale``, ``stages`` and its own parameters); returns a
:class:`~demobot.rewards.base.RewardTerm` whose ``value(ctx: RewardContext) -> Tensor [N]`` is the
unscaled term. The reward manager multiplies by ``scale`` and zeroes it outside ``stages``.
"""
from demobot.registry import Registry
from demobot.rewards.base import RewardTerm

REWARD_TERM = Registry("reward_term", "value(RewardContext) -> [N] unscaled; scale and stages from config",
                       base=RewardTerm)
