"""``sim=mujoco``: CPU MuJoCo, one MjData per world, stepped by a pool of threads.

MuJoCo's Python bindings release the GIL inside mj_step, so threads over chunks of worlds run in
parallel. Tensors are float64 (MuJoCo's own precision), so snapshots restore bit-exactly.
"""
from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from typing import Optional

import mujoco
import numpy as np
import torch

from demobot.sim.base import BatchedSim, Control
from demobot.sim.registry import SIM

_FIELDS = {"qpos", "qvel", "act", "ctrl", "qacc_warmstart", "time", "xpos", "xquat", "xipos", "site_xpos"}


@SIM.register("mujoco")
class MujocoCPUSim(BatchedSim):
    name = "mujoco"

    def __init__(self, scene, num_worlds: int = 1, device: str = "cpu", nthread: int = 0):
        super().__init__(scene, num_worlds, "cpu")
        self.dtype = torch.float64
        self.nthread = int(nthread) or min(os.cpu_count() or 1, self.num_worlds)
        self.datas = [mujoco.MjData(self.model) for _ in range(self.num_worlds)]
        self._pool = ThreadPoolExecutor(self.nthread) if self.nthread > 1 else None
        self._chunks = np.array_split(np.arange(self.num_worlds), self.nthread)
        self._bad_before = None
        self.reset(torch.ones(self.num_worlds, dtype=torch.bool))

    def _map(self, fn) -> None:
        if self._pool is None:
            fn(range(self.num_worlds))
        else:
            list(self._pool.map(fn, self._chunks))

    def get(self, field: str) -> torch.Tensor:
        if field not in _FIELDS:
            raise KeyError(f"mujoco sim has no field '{field}'")
        return torch.from_numpy(np.stack([np.asarray(getattr(d, field)) for d in self.datas]))

    def set(self, field: str, value: torch.Tensor, world_ids=None) -> None:
        ids = self._ids(world_ids).tolist()
        v = torch.as_tensor(value).detach().cpu().double().numpy()
        for k, i in enumerate(ids):
            if field == "time":
                self.datas[i].time = float(v[k])
            else:
                getattr(self.datas[i], field)[:] = v[k]

    def contact_count(self) -> torch.Tensor:
        return torch.tensor([d.ncon for d in self.datas], dtype=torch.int32)

    _FULL = (mujoco.mjtWarning.mjWARN_CONTACTFULL, mujoco.mjtWarning.mjWARN_CNSTRFULL)

    def overflow(self) -> torch.Tensor:
        # CPU MuJoCo grows its arena; it only drops constraints when the arena itself is full.
        return torch.tensor([any(d.warning[w].number > 0 for w in self._FULL) for d in self.datas])

    def clear_overflow(self, mask: torch.Tensor) -> None:
        # the warning counters only go back to zero in mj_resetData, which a restored world skips
        for i in torch.as_tensor(mask, dtype=torch.bool).cpu().nonzero().flatten().tolist():
            for w in self._FULL:
                self.datas[i].warning[w].number = 0

    def nan(self) -> torch.Tensor:
        # mj_step resets a world whose state went bad (NaN/Inf/huge) and only warns, so the state seen
        # afterwards is finite: the warning counters since the last step tell which worlds it was
        counts = self._bad_counts()
        bad = torch.from_numpy(counts > self._bad_before) if self._bad_before is not None else torch.zeros(
            self.num_worlds, dtype=torch.bool)
        return bad | super().nan()

    def _bad_counts(self) -> np.ndarray:
        w = mujoco.mjtWarning
        return np.array([sum(d.warning[k].number for k in (w.mjWARN_BADQPOS, w.mjWARN_BADQVEL, w.mjWARN_BADQACC))
                         for d in self.datas])

    def step(self, nsubsteps: int = 1, control: Optional[Control] = None) -> None:
        m = self.model
        self._bad_before = self._bad_counts()
        if control is None:  # nothing between substeps: each thread runs all of them for its worlds
            def run_all(chunk):
                for i in chunk:
                    for _ in range(nsubsteps):
                        mujoco.mj_step(m, self.datas[i])
                    mujoco.mj_kinematics(m, self.datas[i])

            self._map(run_all)
            return
        for _ in range(nsubsteps):
            self.set("ctrl", control(self))

            def run(chunk):
                for i in chunk:
                    mujoco.mj_step(m, self.datas[i])

            self._map(run)
        self.forward_kinematics()

    def forward_kinematics(self) -> None:
        m = self.model

        def run(chunk):
            for i in chunk:
                mujoco.mj_kinematics(m, self.datas[i])

        self._map(run)

    def forward(self) -> None:
        m = self.model

        def run(chunk):
            for i in chunk:
                mujoco.mj_forward(m, self.datas[i])

        self._map(run)

    def reset(self, mask: torch.Tensor, forward: bool = True) -> None:
        home = self.info.home_qpos
        for i in self._ids(mask).tolist():
            d = self.datas[i]
            mujoco.mj_resetData(self.model, d)
            d.qpos[:] = home
            if forward:
                mujoco.mj_forward(self.model, d)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown()
