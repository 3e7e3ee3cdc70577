"""Figure 6: mean sub-goals reached vs environment steps per ablation, +-std over seeds, one panel per task."""
from __future__ import annotations

import io
import math

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg  # no pyplot: no GUI backend, no global state
from matplotlib.figure import Figure

from demobot.report import names


def figure_png(numbers: dict, smooth: int) -> bytes:
    tasks = numbers["tasks"]
    fig = Figure(figsize=(5.0 * len(tasks), 4.0), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, len(tasks), squeeze=False)[0]
    handles = {}
    every = names.ordered({a for t in tasks for a in numbers["ablations"][t]}, list(names.ABLATIONS))
    colour = names.colours(every)  # one colour per ablation across all panels
    for ax, task in zip(axes, tasks):
        _panel(ax, task, numbers["ablations"][task], numbers["sub_goals"][task], colour, handles)
    if handles:  # one legend for all panels, in the report's order
        order = names.ordered(handles, list(names.ABLATIONS))
        fig.legend([handles[a] for a in order], [names.ablation_name(a) for a in order],
                   loc="outside lower center", ncol=min(len(order), 4), frameon=False, fontsize=9)
    fig.suptitle(f"Sub-goals reached: mean ± std over seeds\n(each seed: rolling mean over {smooth} iterations)",
                 fontsize=9)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=150, bbox_inches="tight")
    return buf.getvalue()


def _panel(ax, task: str, ablations: dict, n_sub: int | None, colour: dict, handles: dict) -> None:
    drawn = False
    for ablation, a in ablations.items():
        c = a["curve"]
        if ablation == "prior_only" or not c["env_steps"]:
            continue
        x, m, s, n = (np.array(c[k], dtype=float) for k in ("env_steps", "mean", "std", "n_seeds"))
        (line,) = ax.plot(x, m, color=colour[ablation], lw=1.6, label=a["name"])
        band = n >= 2  # a band needs two seeds; where one seed is left (others behind) the line goes on alone
        ax.fill_between(x, m - s, m + s, where=band, color=colour[ablation], alpha=0.2, lw=0)
        handles.setdefault(ablation, line)
        drawn = True
    prior = ablations.get("prior_only")
    if prior and math.isfinite(prior["eval"]["mean"]):  # no training: its eval as a horizontal line
        line = ax.axhline(prior["eval"]["mean"], color=colour["prior_only"], ls="--", lw=1.2, label=prior["name"])
        handles.setdefault("prior_only", line)
    if not drawn:
        ax.text(0.5, 0.5, "no training iteration ended an episode yet", ha="center", va="center",
                transform=ax.transAxes, fontsize=9, color="#666666")
    ax.set_title(f"{names.task_name(task)} ({task})", fontsize=10)
    ax.set_xlabel("environment steps")
    ax.set_ylabel("sub-goals reached")
    if n_sub:
        ax.set_ylim(-0.1, n_sub + 0.2)
        ax.set_yticks(range(n_sub + 1))
    ax.ticklabel_format(axis="x", style="sci", scilimits=(0, 3))
    ax.grid(alpha=0.3)
