"""Session 33's single_one_step run against session 9-10's seed 1 (the best single-arm run before it), per env step:
training sub-goals, success and the goal threshold.

    python docs/results/single_arm_cpu_session33/plot_run.py   # -> run_curve.png beside this file
"""
import csv
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
RUNS = {
    "session 33 (sync's settings, 128 worlds)": HERE / "metrics_columns.csv",
    "sessions 9-10, seed 1 (64 worlds)": HERE.parent / "single_arm_cpu_session10" / "metrics_seed1_columns.csv",
}


def series(rows, key, scale=1.0):
    pts = [(int(r["env_steps"]) / 1e6, float(r[key]) * scale) for r in rows if r.get(key) not in (None, "", "nan")]
    return [p for p in pts if not math.isnan(p[1])]


def smooth(pts, k=50):
    # trailing mean over k iterations: one iteration's ended episodes are a handful at 64-128 worlds
    out = []
    for i in range(len(pts)):
        win = [y for _, y in pts[max(0, i - k + 1): i + 1]]
        out.append((pts[i][0], sum(win) / len(win)))
    return out


fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
for n, (label, path) in enumerate(RUNS.items()):
    rows = list(csv.DictReader(open(path)))
    for ax, key, scale in ((axes[0], "subgoals_reached", 1.0), (axes[1], "success_rate", 100.0),
                           (axes[2], "curriculum/delta_goal", 100.0)):
        pts = series(rows, key, scale)
        x, y = zip(*(pts if key.startswith("curriculum") else smooth(pts)))
        ax.plot(x, y, color=f"C{n}", label=label)
axes[0].set_ylabel("sub-goals reached (of 5), ended episodes")
axes[1].set_ylabel("success, ended episodes (%)")
axes[2].set_ylabel("goal threshold (cm)")
axes[2].set_yscale("log")
for ax in axes:
    ax.set_xlabel("env steps (M)")
axes[0].legend(fontsize=8)
fig.suptitle("single_one_step, CPU MuJoCo, training curves (50-iteration trailing mean)")
fig.tight_layout()
fig.savefig(HERE / "run_curve.png", dpi=110)
