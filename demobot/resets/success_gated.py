"""``reset=success_gated``: the report's success-gated reset (sec. 3.2).

On failure in segment S_i, a world goes back to s0 with probability p_init; otherwise it starts from
a stored successful terminal state of S_{i-1} and continues in S_i. Each segment keeps a ring
buffer of such states, filled from the simulator's snapshots as worlds complete it.
"""
from __future__ import annotations

from typing import Optional

import torch

from demobot.resets.base import ResetStrategy
from demobot.resets.registry import RESET
from demobot.sim.base import STATE_FIELDS, BatchedSim, SimState


@RESET.register("success_gated")
class SuccessGatedReset(ResetStrategy):
    def __init__(self, num_worlds, num_segments=1, device="cpu", generator=None, pos_noise=0.10, rot_noise=0.10,
                 p_init: float = 0.9, capacity: int = 256):
        super().__init__(num_worlds, num_segments, device, generator, pos_noise, rot_noise)
        if not 0.0 <= p_init <= 1.0:
            raise ValueError(f"reset.p_init must be in [0, 1], got {p_init}")
        self.p_init, self.capacity = float(p_init), int(capacity)
        self.buffers: list[Optional[SimState]] = [None] * self.num_segments  # terminal states of segment i
        self.count = torch.zeros(self.num_segments, dtype=torch.long)
        self.head = torch.zeros(self.num_segments, dtype=torch.long)

    def record_success(self, sim: BatchedSim, world_ids, segment) -> None:
        ids = sim._ids(world_ids)
        segment = torch.as_tensor(segment, device=sim.device).expand(ids.numel())
        for s in segment.unique().tolist():
            if s < 0 or s >= self.num_segments - 1:  # the last segment's end is the episode's success
                continue
            sel = ids[segment == s]
            snap = sim.snapshot(sel)
            buf = self.buffers[s]
            if buf is None:
                buf = self.buffers[s] = SimState(*(
                    torch.zeros((self.capacity,) + getattr(snap, f).shape[1:], dtype=getattr(snap, f).dtype,
                                device=sim.device) for f in STATE_FIELDS))
            n = len(snap)
            slots = (self.head[s] + torch.arange(n)) % self.capacity
            for f in STATE_FIELDS:
                getattr(buf, f)[slots.to(sim.device)] = getattr(snap, f)
            self.head[s] = (self.head[s] + n) % self.capacity
            self.count[s] = min(self.capacity, int(self.count[s]) + n)

    def reset(self, sim: BatchedSim, world_ids, failed_segment=None) -> torch.Tensor:
        ids = sim._ids(world_ids)
        start = torch.zeros(ids.numel(), dtype=torch.long, device=self.device)
        if failed_segment is None or ids.numel() == 0:
            self.reset_to_initial(sim, ids)
            return start
        failed = torch.as_tensor(failed_segment, device=self.device).long()
        prev = failed - 1
        have = (prev >= 0) & (self.count.to(self.device)[prev.clamp(min=0)] > 0)
        u = torch.rand(ids.numel(), generator=self.generator).to(self.device)
        from_buffer = have & (u >= self.p_init)
        self.reset_to_initial(sim, ids[~from_buffer.to(ids.device)])
        for p in prev[from_buffer].unique().tolist():
            sel = from_buffer & (prev == p)
            n = int(sel.sum())
            pick = torch.randint(int(self.count[p]), (n,), generator=self.generator).to(sim.device)
            sim.restore(self.buffers[p].index(pick), ids[sel.to(ids.device)])
            start[sel] = p + 1
        return start

    def state_dict(self) -> dict:
        return {"buffers": [None if b is None else {f: getattr(b, f).cpu() for f in STATE_FIELDS} for b in self.buffers],
                "count": self.count.clone(), "head": self.head.clone()}

    def load_state_dict(self, state: dict) -> None:
        self.buffers = [None if b is None else SimState(*(b[f].to(self.device) for f in STATE_FIELDS)) for b in state["buffers"]]
        self.count, self.head = state["count"].clone(), state["head"].clone()
