"""Registry ``reset``.

Contract: built as ``factory(num_worlds=int, num_segments=int, device=str, generator=torch.Generator, **params)``;
returns a :class:`~demobot.resets.base.ResetStrategy`. ``reset(sim, mask, failed_segment)`` resets the
worlds of the [N] bool mask (``failed_segment`` [N]: the segment each failed in, -1 after a success) and
returns the segment each world starts in, [N]; ``record_success(sim, mask, segment)`` offers the terminal
states of the masked worlds, which just completed their ``segment`` [N]. Masks, not index lists, so the
environment step never waits for the device (see demobot/utils/worlds.py).
"""
from demobot.registry import Registry
from demobot.resets.base import ResetStrategy

RESET = Registry("reset", "reset(sim, mask [N], failed_segment [N]) -> start segment [N]; record_success(sim, mask, segment)",
                 base=ResetStrategy)
