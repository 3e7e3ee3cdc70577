"""report.md: the figure, the tables, links to the rollout videos and what is missing, with how it was computed."""
from __future__ import annotations

import os
from pathlib import Path

from demobot.report import names, tables

OURS = "Motion prior+RL (Ours)"


def report_markdown(sweep: Path, out: Path, numbers: dict, jobs, missing: list[dict], files: dict,
                    settings: dict, notes: list[str]) -> str:
    trained = sum(1 for j in jobs if j.rows)
    evaluated = sum(1 for j in jobs if j.eval is not None)
    md = [f"# Sweep report: {sweep}\n",
          f"{len(jobs)} jobs found ({trained} with metrics, {evaluated} evaluated); "
          f"{len(missing)} missing or incomplete (see [below](#missing-or-incomplete)).\n"]
    md += [f"> {n}\n" for n in notes]

    md += ["## Figure 6: sub-goals reached vs environment steps\n", f"![figure 6]({files['figure']})\n",
           f"Solid: mean over seeds of `subgoals_reached` (episodes that ended in an iteration and started from "
           f"s0); band: ± one standard deviation over seeds (population std, shown where two or more seeds cover "
           f"the point). Each seed's curve is {_smoothing(settings['smooth'])} of the iterations that "
           f"ended an episode (iterations where none ended are skipped), interpolated linearly onto the union of "
           f"the seeds' env-step points, never beyond a seed's last iteration. The dashed line is the motion prior "
           f"replayed (`prior_only`, its eval mean).\n"]

    header, rows, foot = tables.table3_rows(numbers)
    md += ["## Table 3: sub-goals reached\n", "Mean over seeds of eval sub-goals reached (`eval.json`: "
           "`subgoals_reached_mean`, episodes from randomized initial object poses, deterministic policy) / the "
           "task's number of sub-goals. — : no evaluated run.\n", tables.markdown(header, rows, bold_row=OURS)]
    md += [f"\\{n}\n" for n in foot]  # escaped: a line starting with "* " would be a list item
    md += [f"Also as [{files['table3']}]({files['table3']}).\n"]

    md += ["## Ablations\n", f"final sub-goals (train): each seed's mean `subgoals_reached` over its last "
           f"{settings['last']} iterations that ended an episode, then mean ± std over seeds. eval: mean ± std over "
           f"seeds of each seed's eval mean; success: mean over seeds. steps to k: environment steps at which the "
           f"seed-mean curve of the figure first reaches k sub-goals. seeds (trained/eval): seeds with metrics.csv / "
           f"with eval.json (failed jobs are left out).\n"]
    for task in numbers["tasks"]:
        header, rows = tables.ablation_rows(numbers, task)
        md += [f"### {names.task_name(task)} ({task}), {numbers['sub_goals'][task] or '?'} sub-goals\n",
               tables.markdown(header, rows), f"Also as [{files['ablations'][task]}]({files['ablations'][task]}).\n"]

    md += ["## Rollout videos\n"]
    videos = [j for j in jobs if j.video is not None]
    md += [f"- {j.task} / {names.ablation_name(j.ablation)} (`{j.ablation}`) / seed {j.seed}: "
           f"[{j.video.name}]({_rel(j.video, out)})" for j in videos] or ["none yet (stage=eval writes rollout.mp4)"]
    md += [""]

    md += ["## Missing or incomplete\n"]
    if missing:
        md += [tables.markdown(["task", "ablation", "seed", "folder", "why"],
                               [[m["task"], m["ablation"], str(m["seed"]), _rel(m["dir"], out) if m["dir"] else "—",
                                 "; ".join(m["why"])] for m in missing])]
    else:
        md += ["Nothing: every job has its metrics and its eval.\n"]
    return "\n".join(md)


def _smoothing(k: int) -> str:
    return "the raw values (--smooth 1)" if k == 1 else f"a trailing rolling mean over {k}"


def _rel(path, out: Path) -> str:
    """A link that still works when the sweep folder (with its report/) is moved or copied elsewhere."""
    return Path(os.path.relpath(Path(path).resolve(), out.resolve())).as_posix()
