"""The report's names and colours for ablations and tasks (report sec. 4.1, figure 6, table 3)."""
from __future__ import annotations

# Figure 6's curves in the report's wandb colours (\definecolor in the report's preamble), then the baselines.
ABLATIONS = {
    "none": ("Ours (full)", "#F0434F"),              # wandb-red
    "no_prior": ("w/o motion prior", "#538AE5"),     # wandb-blue
    "no_segment": ("w/o temporal segment", "#AC6F50"),  # wandb-brown
    "no_clip": ("w/o residual clip", "#9BBE50"),     # wandb-green
    "no_pregrasp": ("w/o pre grasp", "#DC4BDC"),     # wandb-purple
    "no_reset": ("w/o reset", "#5BC5DB"),            # wandb-cyan
    "rl_only": ("RL only", "#7F7F7F"),               # not in figure 6; grey
    "prior_only": ("Motion prior only", "#333333"),  # a dashed line at its eval (no training)
}
# colours for ablations a user adds (conf/ablation/<new>.yaml), none of them a report colour
EXTRA_COLOURS = ["#E5A50A", "#1A5FB4", "#26A269", "#813D9C", "#C64600", "#5E5C64"]

TASKS = {"sync": "Synchronous task", "async": "Asynchronous task",
         "single_one_step": "Single-arm one-step task", "single_multi_step": "Single-arm multi-step task"}

# table 3's rows: (label, the ablation that gives it, the stand-in when that ablation has no run)
TABLE3_ROWS = [("Motion prior-only", "prior_only", None),
               ("RL-only", "rl_only", "no_prior"),  # conf/ablation: no_prior switches what rl_only switches
               ("Motion prior+RL (Ours)", "none", None)]


def ablation_name(ablation: str) -> str:
    return ABLATIONS.get(ablation, (ablation, None))[0]


def task_name(task: str) -> str:
    return TASKS.get(task, task)


def ordered(keys, order) -> list:
    """``keys`` in the report's order (``order``), the others after them alphabetically."""
    keys = set(keys)
    return [k for k in order if k in keys] + sorted(keys - set(order))


def colours(ablations) -> dict:
    """A colour for every ablation: the report's where it has one, otherwise the next extra colour."""
    ablations = list(ablations)
    extra = iter(EXTRA_COLOURS * (1 + len(ablations) // len(EXTRA_COLOURS)))
    return {a: ABLATIONS[a][1] if a in ABLATIONS else next(extra) for a in ablations}
