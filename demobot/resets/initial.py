"""``reset=initial``: always back to s0 (what ``ablation=no_reset`` selects)."""
from demobot.resets.base import ResetStrategy
from demobot.resets.registry import RESET

RESET.register("initial", ResetStrategy)
