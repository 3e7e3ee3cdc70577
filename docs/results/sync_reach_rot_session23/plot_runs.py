"""Session 23's runs against run S from scratch (session 22): reach segments completed / ended, dense lift
reward per step and rollout means past the residual clip, against environment steps (0.25M-step bins).

    python docs/results/sync_reach_rot_session23/plot_runs.py    # -> runs.png beside this file
"""
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
RUNS = {"S (position-only reach; session 22, then resumed)": [HERE.parent / "sync_scratch_session22" / "metrics_S.csv",
                                                              HERE / "metrics_S_resumed.csv"],
        "B0 (S, bound loss off)": [HERE / "metrics_B0.csv"],
        "R0 (S, palm orientation 0.26 rad at once)": [HERE / "metrics_R0.csv"],
        "R2 (S, orientation through reach_rot_threshold)": [HERE / "metrics_R2.csv"],
        "T (from scratch, orientation 0.26 rad)": [HERE / "metrics_T.csv"]}
BIN = 0.25e6


def binned(paths):
    rows = [r for p in paths for r in csv.DictReader(open(p, newline=""))]
    col = {k: np.array([float(r[k]) if r.get(k) not in (None, "", "nan") else 0.0 for r in rows])
           for k in ("env_steps", "reach_attempts", "reach_success_rate", "reward/lift_progress", "ppo/beyond_bound")}
    idx = (col["env_steps"] // BIN).astype(int)
    n = np.bincount(idx)
    keep = n > 0
    ended = np.bincount(idx, col["reach_attempts"])
    done = np.bincount(idx, col["reach_attempts"] * col["reach_success_rate"])
    with np.errstate(invalid="ignore", divide="ignore"):  # empty bins are dropped by ``keep``
        reach, lift = 100 * done / ended, np.bincount(idx, col["reward/lift_progress"]) / n
        beyond = 100 * np.bincount(idx, col["ppo/beyond_bound"]) / n
    x = (np.arange(len(n)) + 0.5) * BIN / 1e6
    return x[keep], reach[keep], lift[keep], beyond[keep]


def plot_row(ax, runs: dict) -> None:
    """Three axes: reach completed, dense lift reward, means past the clip; ``runs``: name -> (paths, line style)."""
    for name, (paths, style) in runs.items():
        x, reach, lift, beyond = binned(paths)
        for a, y in zip(ax, (reach, lift, beyond)):
            a.plot(x, y, style, marker=".", label=name)
    for a, t in zip(ax, ("reach segments completed / ended (%)", "dense lift reward per step",
                         "rollout means past the residual clip (%)")):
        a.set_xlabel("env steps (M)")
        a.set_title(t)
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=7)


def main() -> None:
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.2))
    plot_row(ax, {name: (paths, "-") for name, paths in RUNS.items()})
    fig.tight_layout()
    fig.savefig(HERE / "runs.png", dpi=110)


if __name__ == "__main__":
    main()
