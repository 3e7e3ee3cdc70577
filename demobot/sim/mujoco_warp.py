"""``sim=mujoco_warp``: all worlds in one MuJoCo Warp model, torch views on Warp's own memory.

On CUDA the physics step is captured once as a CUDA graph and replayed (mjlab measured ~6x faster
collection than plain launches); torch and Warp share one stream, so no host synchronisation is
needed between a torch write and the next step. On CPU, Warp runs the same kernels (that is how CI
tests this backend), without graphs. Warp is imported here, not at DemoBot's import.
"""
from __future__ import annotations

from typing import Optional

import mujoco
import torch

from demobot.sim.base import BatchedSim, Control
from demobot.sim.registry import SIM

_FIELDS = ("qpos", "qvel", "act", "ctrl", "qacc_warmstart", "time", "xpos", "xquat", "xipos", "site_xpos")


@SIM.register("mujoco_warp")
class MujocoWarpSim(BatchedSim):
    name = "mujoco_warp"

    def __init__(self, scene, num_worlds: int = 1, device: str = "cuda", nconmax: int = 64, njmax: int = 256,
                 graph: bool = True):
        import warp as wp

        wp.config.log_level = wp.LOG_WARNING  # no line per loaded kernel module
        import mujoco_warp as mjw

        if device.startswith("cuda") and not torch.cuda.is_available():
            device = "cpu"
        super().__init__(scene, num_worlds, device)
        self.wp, self.mjw = wp, mjw
        wp.init()
        self.dtype = torch.float32
        self.wp_device = "cpu" if self.device.type == "cpu" else f"cuda:{self.device.index or 0}"
        mjm = self.model
        mjd = mujoco.MjData(mjm)
        mujoco.mj_resetDataKeyframe(mjm, mjd, 0)
        mujoco.mj_forward(mjm, mjd)
        with wp.ScopedDevice(self.wp_device):
            self.m = mjw.put_model(mjm)
            self.d = mjw.put_data(mjm, mjd, nworld=self.num_worlds, nconmax=nconmax, njmax=njmax)
            # CUDA graphs cannot be captured on the legacy default stream: Warp and this sim's torch work
            # share a stream of their own, ordered against the caller's stream without host syncs
            self._torch_stream = torch.cuda.Stream(self.device) if self.device.type == "cuda" else None
            self._stream = wp.stream_from_torch(self._torch_stream) if self._torch_stream is not None else None
        self.nconmax, self.njmax = nconmax, njmax
        self._views = {f: wp.to_torch(getattr(self.d, f)) for f in _FIELDS}
        c = self.d.contact
        self._contact_world = wp.to_torch(c.worldid)
        self._nacon = wp.to_torch(self.d.nacon)
        self._overflow = wp.to_torch(self.d.overflow)
        # mujoco_warp's overflow word also flags a solver that stopped at its iteration limit (ITERATIONS,
        # LS_ITERATIONS): the state is still valid, and CPU MuJoCo does not flag it either. Only buffers
        # that dropped contacts or constraints make a world's state wrong, a fault to reset.
        ot = mjw.OverflowType
        self._fault_bits = int(ot.ALL) & ~int(ot.ITERATIONS | ot.LS_ITERATIONS)
        self._key = torch.full((self.num_worlds,), -1, dtype=torch.int32, device=self.device)
        self._key_wp = wp.from_torch(self._key)
        self._graphs: dict[str, object] = {}
        self.use_graph = bool(graph) and self.device.type == "cuda"

    # --- launching -------------------------------------------------------------------------------
    def _run(self, name: str, fn) -> None:
        """Run ``fn`` (Warp launches only) on torch's stream; on CUDA record it once and replay it."""
        wp = self.wp
        with wp.ScopedDevice(self.wp_device):
            if self._stream is None:
                fn()
                return
            if torch.cuda.is_current_stream_capturing():
                # inside a CUDA graph of a whole env call (envs/step_graph.py), registered with Warp as an
                # external capture: a graph launch is not allowed there, the kernels join it directly
                fn()
                return
            caller = torch.cuda.current_stream(self.device)
            self._torch_stream.wait_stream(caller)  # see the caller's writes (ctrl, qpos)
            with wp.ScopedStream(self._stream):
                if not self.use_graph:
                    fn()
                elif name not in self._graphs:
                    fn()  # compiles and loads every kernel before the capture
                    with wp.ScopedCapture(stream=self._stream) as cap:
                        fn()
                    self._graphs[name] = cap.graph
                else:
                    wp.capture_launch(self._graphs[name])
            caller.wait_stream(self._torch_stream)  # the caller then sees the new state

    def get(self, field: str) -> torch.Tensor:
        try:
            return self._views[field]
        except KeyError:
            raise KeyError(f"mujoco_warp sim has no field '{field}'") from None

    def set(self, field: str, value: torch.Tensor, world_ids=None) -> None:
        view = self.get(field)
        value = torch.as_tensor(value, device=self.device, dtype=view.dtype)
        if world_ids is None:
            view.copy_(value.reshape(view.shape))
        else:
            view[self._ids(world_ids)] = value

    def contact_count(self) -> torch.Tensor:
        n = self._contact_world.shape[0]
        active = torch.arange(n, device=self.device) < self._nacon[0]
        counts = torch.zeros(self.num_worlds, dtype=torch.int32, device=self.device)
        w = self._contact_world.long().clamp(0, self.num_worlds - 1)
        return counts.scatter_add_(0, w, active.int())

    def overflow(self) -> torch.Tensor:
        return (self._overflow & self._fault_bits) != 0

    def clear_overflow(self, mask: torch.Tensor) -> None:
        # mujoco_warp ORs flags into the word and clears it only in reset_data: a world restored from a
        # stored state (success-gated reset) would otherwise stay flagged and be reset again every step
        self._overflow.masked_fill_(torch.as_tensor(mask, device=self.device, dtype=torch.bool), 0)

    # --- time ----------------------------------------------------------------------------------
    def step(self, nsubsteps: int = 1, control: Optional[Control] = None) -> None:
        m, d, mjw = self.m, self.d, self.mjw
        if control is None:  # nothing between substeps: one graph holds all of them
            def steps():
                for _ in range(nsubsteps):
                    mjw.step(m, d)
                mjw.kinematics(m, d)

            self._run(f"step{nsubsteps}", steps)
            return
        for _ in range(nsubsteps):
            self.set("ctrl", control(self))
            self._run("step", lambda: mjw.step(m, d))
        self._run("kinematics", lambda: mjw.kinematics(m, d))

    def forward(self) -> None:
        self._run("forward", lambda: self.mjw.forward(self.m, self.d))

    def reset(self, mask: torch.Tensor, forward: bool = True) -> None:
        mask = torch.as_tensor(mask, device=self.device, dtype=torch.bool)
        self._key.copy_(torch.where(mask, 0, -1).to(torch.int32))  # keyframe 0 is "home"
        self._run("reset", lambda: self.mjw.reset_data_keyframe(self.m, self.d, self._key_wp))
        if forward:
            self.forward()
