"""Registry ``curriculum``.

Contract: a :class:`~demobot.curricula.base.Curriculum` with ``update(stats)`` called once per training
iteration with logged statistics (``success_rate``, ...), ``thresholds()`` giving the values it
controls (read by reward terms through RewardContext.thresholds), ``modify_targets(q_des, stage,
hand_dims, open_pose)`` to change joint targets, and ``state_dict()``/``load_state_dict()``.
"""
from demobot.curricula.base import Curriculum
from demobot.registry import Registry

CURRICULUM = Registry("curriculum", "update(stats); thresholds() -> dict; modify_targets(q_des, stage, ...)",
                      base=Curriculum)
