"""Reset to the task's initial state s0, with the report's randomisation of the objects' initial poses."""
from __future__ import annotations

from typing import Optional

import torch

from demobot.sim.base import BatchedSim
from demobot.utils.rotations import quat_mul, yaw_quat


class ResetStrategy:
    """Base: every reset goes to s0 (the home keyframe) with randomised object poses."""

    def __init__(self, num_worlds: int, num_segments: int = 1, device: str = "cpu",
                 generator: Optional[torch.Generator] = None, pos_noise: float = 0.10, rot_noise: float = 0.10):
        self.num_worlds, self.num_segments = num_worlds, max(1, int(num_segments))
        self.device = torch.device(device)
        self.generator = generator
        self.pos_noise, self.rot_noise = float(pos_noise), float(rot_noise)
        self.robot_start = None  # (qpos addresses, joint angles) of s0's robots, if not the home keyframe

    def set_robot_start(self, qpos_adr: torch.Tensor, q: torch.Tensor) -> None:
        """s0's robot joints (the environment puts them at the motion prior's first frame)."""
        self.robot_start = (qpos_adr, q)

    def _uniform(self, *shape) -> torch.Tensor:
        return (2 * torch.rand(*shape, generator=self.generator) - 1).to(self.device)

    def reset_to_initial(self, sim: BatchedSim, world_ids: torch.Tensor) -> None:
        """s0 with each free object moved by U(+-pos_noise) m in x, y and turned U(+-rot_noise) rad about z.

        One forward at the end: every edit of the state is made first."""
        ids = sim._ids(world_ids)
        if ids.numel() == 0:
            return
        mask = torch.zeros(sim.num_worlds, dtype=torch.bool, device=sim.device)
        mask[ids] = True
        sim.reset(mask, forward=False)
        qpos = sim.get("qpos")[ids].clone()
        k = ids.numel()
        for obj in sim.info.objects:
            if obj.qpos_adr is None:
                continue
            a = obj.qpos_adr
            qpos[:, a:a + 2] += self.pos_noise * self._uniform(k, 2).to(qpos.dtype)
            yaw = self.rot_noise * self._uniform(k).to(qpos.dtype)
            qpos[:, a + 3:a + 7] = quat_mul(yaw_quat(yaw), qpos[:, a + 3:a + 7])
        if self.robot_start is not None:
            adr, q = self.robot_start
            qpos[:, adr.to(qpos.device)] = q.to(qpos)
        sim.set("qpos", qpos, ids)
        sim.forward()

    def reset(self, sim: BatchedSim, world_ids: torch.Tensor,
              failed_segment: Optional[torch.Tensor] = None) -> torch.Tensor:
        self.reset_to_initial(sim, world_ids)
        return torch.zeros(sim._ids(world_ids).numel(), dtype=torch.long, device=self.device)

    def record_success(self, sim: BatchedSim, world_ids: torch.Tensor, segment: torch.Tensor) -> None:
        """Offered the terminal state of worlds that completed ``segment``; the plain reset ignores it."""

    def state_dict(self) -> dict:
        return {}

    def load_state_dict(self, state: dict) -> None:
        pass


