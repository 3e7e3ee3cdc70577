"""Session 13's 90-minute CPU run of the full method on the post base, resumed in session 14: the reach
and lift segments per iteration against environment steps (means over 50 iterations).

    python docs/results/train_sync_cpu_session14/plot_curve.py   # -> curve.png beside this file
"""
import csv
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
rows = list(csv.DictReader(open(HERE / "metrics_columns.csv")))
RESUMED_AT = 1683  # session 13's last checkpoint; session 14 resumed from it (train.resume)


def series(key, k=50):
    """(env steps in M, mean of ``key`` over the last ``k`` iterations that logged it)."""
    pts = [(int(r["env_steps"]) / 1e6, float(r[key])) for r in rows if r[key] not in ("", "nan")]
    pts = [p for p in pts if not math.isnan(p[1])]
    return [(x, sum(y for _, y in pts[max(0, i - k + 1): i + 1]) / len(pts[max(0, i - k + 1): i + 1]))
            for i, (x, _) in enumerate(pts)]


fig, ax = plt.subplots(figsize=(7, 3.8))
for key, label in (("reach_success_rate", "reach segments completed / ended"),
                   ("grasp_and_lift_success_rate", "grasp-and-lift segments completed / ended"),
                   ("subgoals_reached", "sub-goals reached (of 5), episodes from s0")):
    ax.plot(*zip(*series(key)), label=label, lw=1.2)
ax.set_ylabel("rate / sub-goals")
ax2 = ax.twinx()
ax2.plot(*zip(*series("grasp_and_lift_attempts")), color="grey", lw=0.8, ls="--",
         label="lift segments ended per iteration (right axis)")
ax2.set_ylabel("lift segments per iteration")
resumed = next(int(r["env_steps"]) for r in rows if int(r["iteration"]) == RESUMED_AT) / 1e6
ax.axvline(resumed, color="k", ls=":", lw=0.8, label="session 13 stops, session 14 resumes")
ax.set_xlabel("environment steps (M); 64 worlds, CPU MuJoCo, one core")
ax.set_title("sync (post base), full method, seed 0")
h1, l1 = ax.get_legend_handles_labels()
h2, l2 = ax2.get_legend_handles_labels()
ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper left")
fig.tight_layout()
fig.savefig(HERE / "curve.png", dpi=120)
