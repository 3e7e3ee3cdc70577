"""Reset to the task's initial state s0, with the report's randomisation of the objects' initial poses."""
from __future__ import annotations

from typing import Optional

import torch

from demobot.sim.base import BatchedSim
from demobot.utils.rng import rand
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
        return 2 * rand(*shape, generator=self.generator, device=self.device) - 1

    def reset_to_initial(self, sim: BatchedSim, world_ids: torch.Tensor, forward: bool = True) -> None:
        """s0 with each free object moved by U(+-pos_noise) m in x, y and turned U(+-rot_noise) rad about z.

        ``world_ids``: an [N] bool mask (or an index list). The noise is drawn for every world and written
        through the mask, so the step that resets some worlds never waits for the device. One forward at
        the end (``forward=False``: the caller edits more and runs it): every edit of the state comes first."""
        mask = sim.mask(world_ids)
        sim.reset(mask, forward=False)
        qpos = sim.get("qpos").clone()
        n = sim.num_worlds
        for obj in sim.info.objects:
            if obj.qpos_adr is None:
                continue
            a = obj.qpos_adr
            qpos[:, a:a + 2] += self.pos_noise * self._uniform(n, 2).to(qpos)
            yaw = self.rot_noise * self._uniform(n).to(qpos)
            qpos[:, a + 3:a + 7] = quat_mul(yaw_quat(yaw), qpos[:, a + 3:a + 7])
        if self.robot_start is not None:
            adr, q = self.robot_start
            qpos[:, adr.to(qpos.device)] = q.to(qpos)
        sim.set_where("qpos", qpos, mask)
        if forward:
            sim.forward()

    def reset(self, sim: BatchedSim, world_ids: torch.Tensor,
              failed_segment: Optional[torch.Tensor] = None) -> torch.Tensor:
        """Reset the worlds of the mask ``world_ids`` [N]; the segment each world starts in, [N] (0 here)."""
        self.reset_to_initial(sim, world_ids)
        return torch.zeros(sim.num_worlds, dtype=torch.long, device=self.device)

    def record_success(self, sim: BatchedSim, world_ids: torch.Tensor, segment: torch.Tensor) -> None:
        """Offered the terminal state of the worlds of the mask ``world_ids`` [N], which completed their
        ``segment`` [N]; the plain reset ignores it."""

    def state_dict(self) -> dict:
        return {}

    def load_state_dict(self, state: dict) -> None:
        pass


