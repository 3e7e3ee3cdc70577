"""Every number of the report, from the jobs: curves, final and eval sub-goals, steps to k, table 3."""
from __future__ import annotations

import json
import math
from collections import Counter
from pathlib import Path

from demobot.report import names
from demobot.report.collect import Job
from demobot.report.curves import final_value, mean_curve, mean_std, seed_curve, steps_to_reach


def summarize(jobs: list[Job], smooth: int = 5, last: int = 5) -> dict:
    """The report's numbers; failed jobs are left out of them (they are listed as missing)."""
    ok = [j for j in jobs if not j.failed]
    tasks = names.ordered({j.task for j in jobs}, list(names.TASKS))
    out = {"tasks": tasks, "sub_goals": {}, "ablations": {}, "table3": {}}
    for task in tasks:
        mine = [j for j in ok if j.task == task]
        n_sub = _sub_goals(mine)
        out["sub_goals"][task] = n_sub
        order = names.ordered({j.ablation for j in jobs if j.task == task}, list(names.ABLATIONS))
        out["ablations"][task] = {a: _ablation([j for j in mine if j.ablation == a], a, n_sub, smooth, last)
                                  for a in order}
        out["table3"][task] = _table3(out["ablations"][task], n_sub)
    return out


def _ablation(jobs: list[Job], ablation: str, n_sub: int | None, smooth: int, last: int) -> dict:
    trained = [j for j in jobs if j.rows]
    evaluated = [j for j in jobs if j.eval is not None]
    curve = mean_curve([seed_curve(j.rows, smooth) for j in trained])
    final = {str(j.seed): final_value(j.rows, last) for j in trained}
    ev = {str(j.seed): _num(j.eval.get("subgoals_reached_mean")) for j in evaluated}
    success = {str(j.seed): _num(j.eval.get("success_rate")) for j in evaluated}
    f_mean, f_std = mean_std(final.values())
    e_mean, e_std = mean_std(ev.values())
    s_mean, _ = mean_std(success.values())
    return {
        "name": names.ablation_name(ablation), "seeds": sorted(j.seed for j in jobs),
        "seeds_trained": sorted(j.seed for j in trained), "seeds_evaluated": sorted(j.seed for j in evaluated),
        "env_steps": max((j.env_steps for j in trained), default=0),
        "final": {"mean": f_mean, "std": f_std, "per_seed": final},
        "eval": {"mean": e_mean, "std": e_std, "success_rate": s_mean, "per_seed": ev, "success_per_seed": success},
        "steps_to": {str(k): steps_to_reach(curve, k) for k in range(1, (n_sub or 0) + 1)},
        "curve": curve,
        "videos": {str(j.seed): str(j.video) for j in jobs if j.video is not None},
    }


def _table3(ablations: dict, n_sub: int | None) -> dict:
    """Table 3's cells for one task: mean over seeds of eval sub-goals reached, as "k/N"."""
    cells = {}
    for label, ablation, stand_in in names.TABLE3_ROWS:
        source = ablation
        if not _evaluated(ablations.get(ablation)) and stand_in and _evaluated(ablations.get(stand_in)):
            source = stand_in
        ev = (ablations.get(source) or {}).get("eval", {})
        mean = ev.get("mean", math.nan) if _evaluated(ablations.get(source)) else math.nan
        cells[label] = {"ablation": source, "stand_in": source != ablation, "mean": mean, "sub_goals": n_sub,
                        "seeds": len(ev.get("per_seed", {})), "text": cell_text(mean, n_sub)}
    return cells


def cell_text(mean: float, n_sub: int | None) -> str:
    if not math.isfinite(mean):
        return "—"
    k = f"{mean:.1f}".removesuffix(".0")
    return f"{k}/{n_sub if n_sub else '?'}"


def _evaluated(entry: dict | None) -> bool:
    return bool(entry and entry["seeds_evaluated"])


def _sub_goals(jobs: list[Job]) -> int | None:
    """The task's number of sub-goals: from eval.json, else from the processed demo training used."""
    counts = Counter(int(j.eval["sub_goals"]) for j in jobs if j.eval and j.eval.get("sub_goals"))
    if counts:
        return counts.most_common(1)[0][0]
    for j in jobs:
        art = (j.train_summary or {}).get("processed")
        if art and (Path(art) / "processed.json").is_file():
            try:
                return len(json.loads((Path(art) / "processed.json").read_text())["segments"])
            except (OSError, ValueError, KeyError, TypeError):
                continue
    return None


def _num(v) -> float:
    return float(v) if isinstance(v, (int, float)) else math.nan
