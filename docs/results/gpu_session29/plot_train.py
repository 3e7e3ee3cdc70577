"""Sync's goal curriculum from 50 cm down: D30, the CPU run of ../sync_align_session28/ (128 worlds of CPU
MuJoCo, iterations 7,911-8,232), and session 29's GPU run from D30's 8,225 checkpoint (16,384 worlds of
mujoco_warp on an H100, iterations 8,226-8,611), against the iteration: the goal curriculum's threshold
(delta_goal, log scale), the share of ended goal segments completed (what the curriculum reads), the success
rate of ended episodes and sub-goals per ended episode.

    python docs/results/gpu_session29/plot_train.py    # -> train.png beside this file
"""
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
RUNS = {"D30 (CPU, 128 worlds)": HERE.parent / "sync_align_session28" / "metrics_D30.csv",
        "session 29 (H100, 16,384 worlds)": HERE / "train" / "metrics.csv"}
COLS = {"curriculum/delta_goal": "goal threshold delta_goal (m)",
        "goal_success_rate": "goal segments completed / ended",
        "success_rate": "success rate of ended episodes", "subgoals_reached": "sub-goals per ended episode (of 5)"}
END = 0.002  # the curriculum's end, eval's final delta_goal


def value(row: dict, col: str) -> float:
    v = row.get(col, "")
    return float(v) if v not in ("", "nan") else float("nan")


def main() -> None:
    fig, ax = plt.subplots(1, len(COLS), figsize=(18, 4))
    for name, path in RUNS.items():
        rows = list(csv.DictReader(open(path)))
        x = [int(r["iteration"]) for r in rows]
        for a, col in zip(ax, COLS):
            if col in rows[0]:  # the CPU run's file has no success_rate / delta_goal column: left out there
                a.plot(x, [value(r, col) for r in rows], lw=1, label=name)
    for a, title in zip(ax, COLS.values()):
        a.set_title(title)
        a.set_xlabel("iteration")
        a.grid(alpha=0.3)
    ax[0].set_yscale("log")
    ax[0].axhline(END, color="k", ls="--", lw=0.8, label="end (eval's final, 2 mm)")
    ax[0].legend()
    fig.tight_layout()
    fig.savefig(HERE / "train.png", dpi=90)


if __name__ == "__main__":
    main()
