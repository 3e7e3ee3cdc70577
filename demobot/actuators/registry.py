"""Registry ``actuator``.

Contract: built as ``factory(info=SceneInfo, num_worlds=int, device=str, generator=torch.Generator, **params)``;
returns an :class:`~demobot.actuators.base.Actuator` whose ``torque(q, qd, q_des, qd_des)`` maps
joint state and targets [N, nu] to motor torques [N, nu], evaluated every physics substep, and whose
``resample(world_ids)`` draws its per-episode random parameters.
"""
from demobot.actuators.base import Actuator
from demobot.registry import Registry

ACTUATOR = Registry("actuator", "torque(q, qd, q_des, qd_des) -> tau [N,nu] every substep; resample(world_ids)",
                    base=Actuator)
