"""Diagnostics: measure where a prior or a policy breaks (run as modules, e.g. python -m demobot.diagnostics.prior_replay)."""
