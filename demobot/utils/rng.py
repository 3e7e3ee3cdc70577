"""Random draws from the run's one generator, on the generator's own device.

On the GPU the generator lives on the GPU (``components.build_components``): a draw on a CPU generator
followed by ``.to("cuda")`` is a host-to-device copy that waits for the device and cannot be captured in
a CUDA graph. On the CPU this is plain ``torch.rand``, so CPU runs keep their numbers.
"""
from __future__ import annotations

from typing import Optional

import torch


def rand(*shape: int, generator: Optional[torch.Generator], device) -> torch.Tensor:
    """U[0, 1) of ``shape``, drawn on the generator's device and returned on ``device``."""
    where = generator.device if generator is not None else device
    return torch.rand(*shape, generator=generator, device=where).to(device)
