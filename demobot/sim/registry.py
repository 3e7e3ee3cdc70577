"""Registry ``sim``.

Contract: a plug-in is built as ``factory(scene=Scene, num_worlds=int, device=str, **params)`` and
returns a :class:`demobot.sim.base.BatchedSim`. ``auto`` picks ``mujoco_warp`` when CUDA is
available, else ``mujoco``.
"""
from demobot.registry import Registry
from demobot.sim.base import BatchedSim

SIM = Registry("sim", "factory(scene, num_worlds, device) -> BatchedSim (torch tensors, batch-first)", base=BatchedSim)
