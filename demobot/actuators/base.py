"""Actuator base: reads each actuated joint's state from the simulator and returns its torque."""
from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Optional

import torch

from demobot.scene.info import SceneInfo


class Actuator(ABC):
    def __init__(self, info: SceneInfo, num_worlds: int, device: str = "cpu",
                 generator: Optional[torch.Generator] = None, kp_scale: float = 1.0, kd_scale: float = 1.0):
        self.num_worlds, self.device = num_worlds, torch.device(device)
        f = dict(dtype=torch.float32, device=self.device)
        self.kp = torch.as_tensor(info.kp, **f) * kp_scale  # [nu]
        self.kd = torch.as_tensor(info.kd, **f) * kd_scale
        self.effort = torch.as_tensor(info.effort, **f)
        self.velocity = torch.as_tensor(info.velocity, **f)
        self.qpos_adr = torch.as_tensor(info.actuator_qpos_adr, dtype=torch.long, device=self.device)
        self.dof_adr = torch.as_tensor(info.actuator_dof_adr, dtype=torch.long, device=self.device)
        self.generator = generator

    def resample(self, world_ids: Optional[torch.Tensor] = None) -> None:
        """Draw new per-episode parameters for these worlds (none for an ideal actuator)."""

    @abstractmethod
    def torque(self, q: torch.Tensor, qd: torch.Tensor, q_des: torch.Tensor,
               qd_des: Optional[torch.Tensor] = None) -> torch.Tensor:
        """Torques [N, nu] for joint positions/velocities and targets, all [N, nu]."""

    def control(self, q_des: torch.Tensor, qd_des: Optional[torch.Tensor] = None):
        """A ``sim.step`` control callback tracking ``q_des`` [N, nu] through this actuator each substep."""

        def ctrl(sim):
            q = sim.get("qpos")[:, self.qpos_adr].to(torch.float32)
            qd = sim.get("qvel")[:, self.dof_adr].to(torch.float32)
            return self.torque(q, qd, q_des, qd_des)

        return ctrl

    def state_dict(self) -> dict:
        return {}

    def load_state_dict(self, state: dict) -> None:
        pass
