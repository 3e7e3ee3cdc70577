"""Session 33's single_one_step run against session 9-10's seed 1 (the best single-arm run before it), per env step:
training sub-goals, success and the goal threshold.

    python docs/results/single_arm_cpu_session33/plot_run.py   # -> run_curve.png beside this file
"""
from pathlib import Path

import matplotlib

from demobot.report.collect import read_columns
from demobot.report.curves import seed_curve

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
RUNS = {
    "session 33 (sync's settings, 128 worlds)": HERE / "metrics_columns.csv",
    "sessions 9-10, seed 1 (64 worlds)": HERE.parent / "single_arm_cpu_session10" / "metrics_seed1_columns.csv",
}
# (column, scale, trailing mean over iterations: one iteration's ended episodes are a handful at 64-128 worlds;
# the threshold is drawn as it was)
PANELS = (("subgoals_reached", 1.0, 50), ("success_rate", 100.0, 50), ("curriculum/delta_goal", 100.0, 1))

fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
for n, (label, path) in enumerate(RUNS.items()):
    rows = read_columns(path, ["env_steps"] + [key for key, _, _ in PANELS])
    for ax, (key, scale, k) in zip(axes, PANELS):
        x, y = seed_curve(rows, smooth=k, y=key)
        ax.plot(x / 1e6, y * scale, color=f"C{n}", label=label)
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
