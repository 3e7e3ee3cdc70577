"""The 60-minute resume of session 9's single_one_step seed-1 run: training sub-goals and the goal threshold.

    python docs/results/single_arm_cpu_session10/plot_long.py   # -> long_run_curve.png beside this file
"""
import csv
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
rows = list(csv.DictReader(open(HERE / "metrics_seed1_columns.csv")))


def series(key):
    pts = [(int(r["env_steps"]) / 1e6, float(r[key])) for r in rows if r[key] not in ("", "nan")]
    return [p for p in pts if not math.isnan(p[1])]


def smooth(pts, k=50):
    out = []
    for i in range(len(pts)):
        win = [y for _, y in pts[max(0, i - k + 1): i + 1]]
        out.append((pts[i][0], sum(win) / len(win)))
    return out


fig, ax = plt.subplots(figsize=(7, 3.6))
for key, label in (("subgoals_reached", "sub-goals reached (of 5), ended episodes"),):
    x, y = zip(*smooth(series(key)))
    ax.plot(x, y, label=label)
ax.axvline(int(rows[1579]["env_steps"]) / 1e6, color="grey", ls=":", label="session 9's stop (eval 1.00 / 5)")
ax.set_xlabel("env steps (M)")
ax.set_ylabel("sub-goals")
ax2 = ax.twinx()
x, y = zip(*series("curriculum/delta_goal"))
ax2.plot(x, [1000 * v for v in y], color="C3", lw=1, label="goal threshold (mm)")
ax2.set_ylabel("goal threshold (mm)", color="C3")
ax.legend(loc="upper left", fontsize=8)
ax.set_title("single_one_step, seed 1, CPU MuJoCo, 64 worlds (50-iteration mean)")
fig.tight_layout()
fig.savefig(HERE / "long_run_curve.png", dpi=110)
