"""The goal curriculum's limit cycle and `settle`, against the iteration. Left two: sync on the GPU (16,384 worlds),
session 29's last 150 iterations (promote_at 0.8) and this session's 151 (promote_at 0.7): the threshold delta_goal
and the share of the goal segments ended in each iteration that completed (what the curriculum reads). Right: the
two CPU runs of settle_cpu/ (128 worlds from the 8,762 policy, promote_at 0.7), settle 0 against 11.

    python docs/results/gpu_session30/plot_cycle.py    # -> cycle.png beside this file
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "gpu_session29"))
from plot_train import value  # noqa: E402

GPU = {"session 29 (promote_at 0.8)": (HERE.parent / "gpu_session29" / "train" / "metrics.csv", 8462),
       "session 30 (promote_at 0.7)": (HERE / "train" / "metrics.csv", 0)}
CPU = {f"settle {s}": HERE / "settle_cpu" / f"metrics_S{s}.csv" for s in (0, 11)}


def rows(path: Path, first: int = 0) -> list[dict]:
    return [r for r in csv.DictReader(open(path)) if int(r["iteration"]) >= first]


def main() -> None:
    fig, ax = plt.subplots(1, 3, figsize=(16, 4))
    for name, (path, first) in GPU.items():
        rs = rows(path, first)
        x = [int(r["iteration"]) for r in rs]
        ax[0].plot(x, [100 * value(r, "curriculum/delta_goal") for r in rs], lw=1, label=name)
        ax[1].plot(x, [value(r, "goal_success_rate") for r in rs], lw=0.8, label=name)
    for name, path in CPU.items():
        rs = rows(path)
        ax[2].plot([int(r["iteration"]) for r in rs], [100 * value(r, "curriculum/delta_goal") for r in rs], lw=1, label=name)
    ax[1].axhline(0.7, color="k", ls="--", lw=0.8, label="promote_at 0.7")
    ax[1].axhline(0.2, color="k", ls=":", lw=0.8, label="demote_at 0.2")
    titles = ["GPU: goal threshold delta_goal (cm)", "GPU: goal segments completed / ended",
              "CPU, 128 worlds: delta_goal (cm)"]
    for a, title in zip(ax, titles):
        a.set_title(title)
        a.set_xlabel("iteration")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / "cycle.png", dpi=90)


if __name__ == "__main__":
    main()
