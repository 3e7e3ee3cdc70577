"""Session 24's runs in 0.25M-step bins: reach segments completed / ended, dense lift reward per step and
rollout means past the residual clip; top row the runs from R2's policy (16.44M steps on), bottom row those
from scratch. Dashed: before the lift's reach target was fixed (676bcb5), solid: after (af9c074).

    python docs/results/sync_switch_session24/plot_runs.py    # -> runs.png beside this file
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "sync_reach_rot_session23"))
from plot_runs import plot_row  # noqa: E402  (session 23's binning and axes)

R23 = HERE.parent / "sync_reach_rot_session23"
ROWS = [{"R2 (session 23)": ([R23 / "metrics_R2.csv"], "--"),
         "X: R2 + switch_blend_s 0.5": ([HERE / "metrics_X.csv"], "--"),
         "Y: R2 + reach_min_phase 0.8": ([HERE / "metrics_Y.csv"], "--"),
         "F1: R2, target fixed": ([HERE / "metrics_F1.csv"], "-"),
         "F3: F1 + switch_blend_s 0.5": ([HERE / "metrics_F3.csv"], "-")},
        {"Z: scratch, reach_min_phase 0.9": ([HERE / "metrics_Z.csv"], "--"),
         "C: scratch (Z's control)": ([HERE / "metrics_C.csv"], "--"),
         "F2: Z at 2.5M, target fixed": ([HERE / "metrics_F2.csv"], "-")}]


def main() -> None:
    fig, ax = plt.subplots(2, 3, figsize=(16, 8))
    for row, runs in zip(ax, ROWS):
        plot_row(row, runs)
    fig.tight_layout()
    fig.savefig(HERE / "runs.png", dpi=100)


if __name__ == "__main__":
    main()
