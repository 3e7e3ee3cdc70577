"""``reset=success_gated``: the report's success-gated reset (sec. 3.2).

On failure in segment S_i, a world goes back to s0 with probability p_init; otherwise it starts from
a stored successful terminal state of S_{i-1} and continues in S_i. Each segment keeps a ring
buffer of such states, filled from the simulator's snapshots as worlds complete it.

Everything is masked tensor work on the simulator's device, with fixed shapes: the worlds that completed
a segment are written into its ring buffer at ranked slots (the others into a spare row past the end),
and a reset draws a buffer row for every world and keeps it where the mask says. Nothing waits for the
device, so the environment step can run as one CUDA graph; the buffer counters stay on the device.
"""
from __future__ import annotations

from typing import Optional

import torch

from demobot.resets.base import ResetStrategy
from demobot.resets.registry import RESET
from demobot.sim.base import STATE_FIELDS, BatchedSim, SimState
from demobot.utils.rng import rand


@RESET.register("success_gated")
class SuccessGatedReset(ResetStrategy):
    def __init__(self, num_worlds, num_segments=1, device="cpu", generator=None, pos_noise=0.10, rot_noise=0.10,
                 p_init: float = 0.9, capacity: int = 256):
        super().__init__(num_worlds, num_segments, device, generator, pos_noise, rot_noise)
        if not 0.0 <= p_init <= 1.0:
            raise ValueError(f"reset.p_init must be in [0, 1], got {p_init}")
        self.p_init, self.capacity = float(p_init), int(capacity)
        # terminal states of segment i: capacity rows and one spare row that masked-out worlds write into
        self.buffers: list[Optional[SimState]] = [None] * self.num_segments
        self.count = torch.zeros(self.num_segments, dtype=torch.long, device=self.device)
        self.head = torch.zeros(self.num_segments, dtype=torch.long, device=self.device)

    def _allocate(self, sim: BatchedSim) -> None:
        for s in range(self.num_segments - 1):  # the last segment's end is the episode's success
            self.buffers[s] = SimState(*(torch.zeros((self.capacity + 1,) + sim.get(f).shape[1:],
                                                     dtype=sim.get(f).dtype, device=sim.device) for f in STATE_FIELDS))

    def record_success(self, sim: BatchedSim, world_ids, segment) -> None:
        mask = sim.mask(world_ids)
        segment = torch.as_tensor(segment, device=sim.device).reshape(-1).expand(sim.num_worlds)
        if self.buffers[0] is None and self.num_segments > 1:
            self._allocate(sim)
        state = {f: sim.get(f) for f in STATE_FIELDS}
        for s in range(self.num_segments - 1):
            sel = mask & (segment == s)
            rank = sel.long().cumsum(0) - 1
            slot = torch.where(sel, (self.head[s].to(sim.device) + rank) % self.capacity, self.capacity)
            buf = self.buffers[s]
            for f in STATE_FIELDS:
                getattr(buf, f).index_copy_(0, slot, state[f].to(getattr(buf, f).dtype))
            n = sel.sum().to(self.device)
            self.head[s] = (self.head[s] + n) % self.capacity
            self.count[s] = torch.clamp(self.count[s] + n, max=self.capacity)

    def reset(self, sim: BatchedSim, world_ids, failed_segment=None) -> torch.Tensor:
        mask = sim.mask(world_ids)
        n = sim.num_worlds
        start = torch.zeros(n, dtype=torch.long, device=self.device)
        if failed_segment is None or self.buffers[0] is None:
            self.reset_to_initial(sim, mask)
            return start
        prev = torch.as_tensor(failed_segment, device=self.device).long().reshape(n) - 1
        count = self.count[prev.clamp(min=0)]
        have = (prev >= 0) & (prev < self.num_segments - 1) & (count > 0)
        from_buffer = mask.to(self.device) & have & (rand(n, generator=self.generator, device=self.device) >= self.p_init)
        self.reset_to_initial(sim, mask & ~from_buffer.to(mask.device), forward=False)
        state = {f: sim.get(f).clone() for f in STATE_FIELDS}
        pick = (rand(n, generator=self.generator, device=self.device) * count).long().clamp(max=self.capacity - 1)
        for p in range(self.num_segments - 1):
            sel = (from_buffer & (prev == p)).to(sim.device)
            rows = self.buffers[p].index(pick.to(sim.device))
            for f in STATE_FIELDS:
                m = sel.reshape((-1,) + (1,) * (state[f].dim() - 1))
                state[f] = torch.where(m, getattr(rows, f), state[f])
            start = torch.where(sel.to(self.device), p + 1, start)
        for f in STATE_FIELDS:
            sim.set_where(f, state[f], from_buffer.to(sim.device))
        sim.forward()
        return start

    def state_dict(self) -> dict:
        # copies: the buffers and counters are written in place (.cpu() of a CPU tensor is the tensor itself)
        copy = lambda t: t.to("cpu", copy=True)  # noqa: E731
        return {"buffers": [None if b is None else {f: copy(getattr(b, f)) for f in STATE_FIELDS} for b in self.buffers],
                "count": copy(self.count), "head": copy(self.head)}

    def load_state_dict(self, state: dict) -> None:
        bufs = []
        for b in state["buffers"]:
            if b is not None and b["qpos"].shape[0] == self.capacity:  # a checkpoint from before the spare row
                b = {f: torch.cat([v, v[:1]]) for f, v in b.items()}
            bufs.append(None if b is None else SimState(*(b[f].to(self.device) for f in STATE_FIELDS)))
        self.buffers = bufs
        self.count, self.head = state["count"].to(self.device), state["head"].to(self.device)
