"""The batched simulator interface every ``sim`` plug-in implements.

All tensors are torch, batch-first ``[num_worlds, ...]``, on ``self.device``. Getters may return
views into the simulator's memory (mujoco_warp): treat them as read-only and write through setters.
"""
from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Callable, Optional

import torch

from demobot.scene.scene import Scene
from demobot.utils.worlds import world_mask

# Fields of a snapshot: everything that determines the next step of a world (MuJoCo's
# mjSTATE_INTEGRATION minus what DemoBot never sets: mocap, applied forces, user data).
STATE_FIELDS = ("qpos", "qvel", "act", "ctrl", "qacc_warmstart", "time")


@dataclass
class SimState:
    """Full state of some worlds, as taken by :meth:`BatchedSim.snapshot`."""

    qpos: torch.Tensor  # [k, nq]
    qvel: torch.Tensor  # [k, nv]
    act: torch.Tensor  # [k, na]
    ctrl: torch.Tensor  # [k, nu]
    qacc_warmstart: torch.Tensor  # [k, nv]
    time: torch.Tensor  # [k]

    def __len__(self) -> int:
        return self.qpos.shape[0]

    def index(self, idx: torch.Tensor) -> "SimState":
        return SimState(*(getattr(self, f)[idx] for f in STATE_FIELDS))

    def to(self, device) -> "SimState":
        return SimState(*(getattr(self, f).to(device) for f in STATE_FIELDS))


Control = Callable[["BatchedSim"], torch.Tensor]  # returns ctrl [N, nu] for the coming substep


class BatchedSim(ABC):
    name = "base"

    def __init__(self, scene: Scene, num_worlds: int, device: str):
        if num_worlds < 1:
            raise ValueError(f"sim.num_worlds must be >= 1, got {num_worlds}")
        self.scene, self.model, self.info = scene, scene.model, scene.info
        self.num_worlds, self.device = int(num_worlds), torch.device(device)
        m = self.model
        self.nq, self.nv, self.nu, self.na = m.nq, m.nv, m.nu, m.na
        self.home_qpos = torch.as_tensor(self.info.home_qpos, dtype=torch.float32, device=self.device)

    # --- state ---------------------------------------------------------------------------------
    @abstractmethod
    def get(self, field: str) -> torch.Tensor:
        """One of STATE_FIELDS (or ``xpos``/``xquat``/``site_xpos``) for all worlds."""

    @abstractmethod
    def set(self, field: str, value: torch.Tensor, world_ids: Optional[torch.Tensor] = None) -> None:
        """Write a field for all worlds, or for ``world_ids`` (value then ``[len(world_ids), ...]``)."""

    def qpos(self) -> torch.Tensor:
        return self.get("qpos")

    def qvel(self) -> torch.Tensor:
        return self.get("qvel")

    def ctrl(self) -> torch.Tensor:
        return self.get("ctrl")

    def body_pose(self, body_ids) -> tuple[torch.Tensor, torch.Tensor]:
        """World positions [N,B,3] and wxyz quaternions [N,B,4] of bodies, after the last step."""
        ids = torch.as_tensor(body_ids, device=self.device, dtype=torch.long)
        return self.get("xpos")[:, ids], self.get("xquat")[:, ids]

    def site_pos(self, site_ids) -> torch.Tensor:
        ids = torch.as_tensor(site_ids, device=self.device, dtype=torch.long)
        return self.get("site_xpos")[:, ids]

    @abstractmethod
    def contact_count(self) -> torch.Tensor:
        """Active contacts per world [N] (int)."""

    @abstractmethod
    def overflow(self) -> torch.Tensor:
        """[N] bool: the world dropped contacts or constraints in the last step (its physics is wrong)."""

    def nan(self) -> torch.Tensor:
        """[N] bool: the world's state holds NaN or Inf."""
        return ~(torch.isfinite(self.get("qpos")).all(1) & torch.isfinite(self.get("qvel")).all(1))

    # --- time ----------------------------------------------------------------------------------
    @abstractmethod
    def step(self, nsubsteps: int = 1, control: Optional[Control] = None) -> None:
        """Advance every world ``nsubsteps`` physics steps; ``control`` sets ctrl before each substep.

        Positions of bodies and sites are recomputed at the end, so getters see the new state.
        """

    @abstractmethod
    def forward(self) -> None:
        """Recompute kinematics and contacts from the current qpos/qvel (after a set or restore)."""

    # --- resets and snapshots --------------------------------------------------------------------
    def _ids(self, world_ids) -> torch.Tensor:
        if world_ids is None:
            return torch.arange(self.num_worlds, device=self.device)
        ids = torch.as_tensor(world_ids, device=self.device)
        if ids.dtype == torch.bool:
            ids = ids.nonzero().squeeze(1)
        return ids.long()

    def mask(self, world_ids=None) -> torch.Tensor:
        """[N] bool: all worlds (None), a bool mask as it is, or the worlds of an index list."""
        return world_mask(world_ids, self.num_worlds, self.device)

    def set_where(self, field: str, value: torch.Tensor, mask: torch.Tensor) -> None:
        """Write ``value`` (all worlds' rows) into the worlds where ``mask`` [N] holds, keep the others.

        The masked write of the environment step: no index list, so nothing waits for the device."""
        view = self.get(field)
        m = mask.reshape((-1,) + (1,) * (view.dim() - 1))
        self.set(field, torch.where(m, value.to(device=view.device, dtype=view.dtype), view))

    def clear_overflow(self, mask: torch.Tensor) -> None:
        """Forget the overflow flags of the worlds where ``mask`` [N] holds (after they were reset or
        restored). Backends whose flags are per step have nothing to clear."""

    @abstractmethod
    def reset(self, mask: torch.Tensor, forward: bool = True) -> None:
        """Worlds where ``mask`` [N] is true go to the home keyframe at rest with zero ctrl.

        ``forward=False`` skips recomputing their kinematics, for a caller that edits the state further and
        calls :meth:`forward` once (on the GPU a forward of every world costs about one physics step)."""

    def snapshot(self, world_ids=None) -> SimState:
        ids = self._ids(world_ids)
        return SimState(*(self.get(f)[ids].clone() for f in STATE_FIELDS))

    def restore(self, state: SimState, world_ids=None) -> None:
        """Put ``state`` (one row per world) into ``world_ids`` and recompute their kinematics."""
        ids = self._ids(world_ids)
        if len(state) != len(ids):
            raise ValueError(f"restore: {len(state)} states for {len(ids)} worlds")
        for f in STATE_FIELDS:
            self.set(f, getattr(state, f).to(self.device), ids)
        self.forward()

