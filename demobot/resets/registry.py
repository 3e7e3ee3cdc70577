"""Registry ``reset``.

Contract: built as ``factory(num_worlds=int, num_segments=int, device=str, generator=torch.Generator, **params)``;
returns a :class:`~demobot.resets.base.ResetStrategy`. ``reset(sim, world_ids, failed_segment)``
resets those worlds and returns the segment index each one starts in; ``record_success(sim,
world_ids, segment)`` offers the terminal states of worlds that just completed ``segment``.
"""
from demobot.registry import Registry
from demobot.resets.base import ResetStrategy

RESET = Registry("reset", "reset(sim, world_ids, failed_segment) -> start segment [k]; record_success(...)",
                 base=ResetStrategy)
