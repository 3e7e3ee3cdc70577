"""World selections as [N] bool masks: what the batched code passes instead of index lists.

An index list from a mask (``nonzero``) makes the host wait for the device and has a data-dependent
size, which a CUDA graph cannot hold; a mask keeps every tensor's shape fixed.
"""
from __future__ import annotations

import torch


def world_mask(world_ids, n: int, device) -> torch.Tensor:
    """[n] bool: every world for None, a bool mask as it is, or the worlds of an index list."""
    if world_ids is None:
        return torch.ones(n, dtype=torch.bool, device=device)
    ids = torch.as_tensor(world_ids, device=device)
    if ids.dtype == torch.bool:
        return ids.reshape(n)
    return torch.zeros(n, dtype=torch.bool, device=device).index_fill_(0, ids.long().reshape(-1), True)
