"""Build the whole report of a sweep folder into ``<out>``: figure, tables, report.md, report.json."""
from __future__ import annotations

import math
from pathlib import Path

from demobot.errors import DemoBotError
from demobot.report.collect import find_jobs
from demobot.report.document import OURS, report_markdown
from demobot.report.figure import figure_png
from demobot.report.missing import expected_jobs, find_missing
from demobot.report.numbers import summarize
from demobot.report.tables import ablation_rows, table3_rows, table_png
from demobot.utils.io import write_atomic, write_json


def build_report(sweep, out=None, smooth: int = 5, last: int = 5) -> dict:
    """Write the report of ``sweep`` into ``out`` (default ``<sweep>/report``); returns what report.json holds.

    Every file is written atomically (temporary file, rename), so a report rebuilt while a sweep runs is never
    seen half-written.
    """
    if smooth < 1 or last < 1:
        raise DemoBotError(f"--smooth and --last must be at least 1 (got {smooth}, {last})")
    sweep = Path(sweep)
    jobs = find_jobs(sweep)
    expected, grid_note = expected_jobs(sweep)
    missing = find_missing(jobs, expected)
    numbers = summarize(jobs, smooth=smooth, last=last)
    out = Path(out) if out else sweep / "report"
    files = {"figure": "figure6.png", "table3": "table3.png",
             "ablations": {t: f"ablations_{t}.png" for t in numbers["tasks"]},
             "markdown": "report.md", "json": "report.json"}
    notes = [grid_note] if grid_note else []
    older = sum(j.older_runs for j in jobs)
    if older:
        notes.append(f"outputs layout: the newest run with results of each seed is used; {older} older runs ignored")

    write_atomic(out / files["figure"], figure_png(numbers, smooth))
    header, rows, _ = table3_rows(numbers)
    write_atomic(out / files["table3"], table_png(header, rows, "Table 3: sub-goals reached (eval)", bold_row=OURS))
    for task, name in files["ablations"].items():
        header, rows = ablation_rows(numbers, task)
        write_atomic(out / name, table_png(header, rows, f"Ablations: {task}"))
    settings = {"smooth": smooth, "last": last}
    write_atomic(out / files["markdown"], report_markdown(sweep, out, numbers, jobs, missing, files, settings, notes))
    report = {"sweep": str(sweep.resolve()), "settings": settings, "files": files, "notes": notes,
              "jobs": [_job(j) for j in jobs], "missing": missing, **numbers}
    write_json(out / files["json"], _finite(report))
    return {"out": str(out), **_finite(report)}


def _job(j) -> dict:
    return {"task": j.task, "ablation": j.ablation, "seed": j.seed, "dir": str(j.dir), "iterations": j.iterations,
            "env_steps": j.env_steps, "trains": j.trains, "failed": j.failed, "evaluated": j.eval is not None,
            "eval": {k: j.eval.get(k) for k in ("subgoals_reached_mean", "subgoals_reached_std", "success_rate",
                                                "sub_goals", "episodes", "policy")} if j.eval else None,
            "video": str(j.video) if j.video else None}


def _finite(x):
    """NaN and inf as null: report.json stays strict JSON."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    return x
