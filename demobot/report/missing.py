"""What a partial sweep lacks: jobs that failed, have not started, or have not trained or evaluated yet."""
from __future__ import annotations

import itertools
from pathlib import Path

from omegaconf import OmegaConf

from demobot.report.collect import EVAL, METRICS, TRAIN_SUMMARY, Job

SWEEP_KEYS = ("task", "ablation", "seed")  # the keys of a job's folder <task>/<ablation>/seed<N>


def expected_jobs(root) -> tuple[set | None, str | None]:
    """(task, ablation, seed) of every job the sweep launches, from ``<sweep>/multirun.yaml``.

    Jobs not started yet have no folder; only the sweep's overrides name them. Returns (None, why) where
    there is no multirun.yaml (an outputs folder) or its overrides cannot be expanded here.
    """
    path = Path(root) / "multirun.yaml"
    if not path.is_file():
        return None, None
    try:
        from hydra.core.override_parser.overrides_parser import OverridesParser

        cfg = OmegaConf.load(path)
        overrides = list(OmegaConf.select(cfg, "hydra.overrides.task", default=[]) or [])
        values = {"ablation": [str(OmegaConf.select(cfg, "hydra.runtime.choices.ablation", default="none"))],
                  "seed": [str(OmegaConf.select(cfg, "seed", default=0))], "task": []}
        for o in OverridesParser.create().parse_overrides(overrides):
            if o.key_or_group in SWEEP_KEYS:
                values[o.key_or_group] = (list(o.sweep_string_iterator()) if o.is_sweep_override()
                                          else [o.get_value_element_as_str()])
        return {(t, a, int(s)) for t, a, s in itertools.product(values["task"], values["ablation"], values["seed"])}, None
    except Exception as e:  # noqa: BLE001 -- e.g. glob() sweeps need Hydra's config loader; report without the grid
        return None, f"could not list the sweep's jobs from {path.name} ({type(e).__name__}: {e})"


def find_missing(jobs: list[Job], expected: set | None = None) -> list[dict]:
    """One entry per incomplete job: task, ablation, seed, folder and the reasons, in the report's words."""
    most = {}  # the most training iterations any job of a task reached: a job with fewer is behind
    for j in jobs:
        if j.rows and not j.failed:
            most[j.task] = max(most.get(j.task, 0), j.iterations)
    out = []
    for j in jobs:
        why = []
        if j.failed:
            why.append(f"failed: {j.failed}")
        why += j.problems
        if j.trains and not j.rows:
            why.append(f"no {METRICS}")
        elif j.trains and j.train_summary is None and not j.failed:
            why.append(f"training not finished (no {TRAIN_SUMMARY}; {j.iterations} iterations so far)")
        time_boxed = bool(j.train_summary and j.train_summary.get("stopped"))  # all jobs had the same time
        if j.trains and j.rows and j.iterations < most.get(j.task, 0) and not time_boxed:
            why.append(f"fewer iterations than the others: {j.iterations} of {most[j.task]}")
        if j.eval is None:
            why.append(f"no {EVAL} (run stage=eval on the sweep)")
        if why:
            out.append({"task": j.task, "ablation": j.ablation, "seed": j.seed, "dir": str(j.dir), "why": why})
    for task, ablation, seed in sorted((expected or set()) - {j.key for j in jobs}):
        out.append({"task": task, "ablation": ablation, "seed": seed, "dir": None,
                    "why": ["not started (no job folder yet)"]})
    return sorted(out, key=lambda m: (m["task"], m["ablation"], m["seed"]))
