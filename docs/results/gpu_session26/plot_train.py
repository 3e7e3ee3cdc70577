"""Sessions 25 and 26 of the sync GPU run (16,384 worlds of mujoco_warp; session 25 on an H100, 26 on an H200)
as one curve against the run's env steps: lift segments completed / ended, the goal reward per step of an
iteration (the align's dense term, r_goal), sub-goals per ended episode, and the share of arm and hand action
means past the residual clip (``ppo/beyond_bound``).

    python docs/results/gpu_session26/plot_train.py    # -> train.png beside this file
"""
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
RUNS = {"session 25 (H100)": HERE.parent / "gpu_session25" / "train" / "metrics.csv",
        "session 26 (H200)": HERE / "train" / "metrics.csv"}
COLS = {"grasp_and_lift_success_rate": "lift completed / ended", "reward/goal": "r_goal (align's dense term)",
        "subgoals_reached": "sub-goals per ended episode (of 5)", "ppo/beyond_bound": "action means past the clip"}


def plot(runs: dict, out: Path) -> None:
    """one panel per COLS column, one line per run (name -> metrics.csv), against the run's env steps"""
    fig, ax = plt.subplots(1, len(COLS), figsize=(18, 4))
    for name, path in runs.items():
        rows = list(csv.DictReader(open(path)))
        x = [float(r["env_steps"]) / 1e6 for r in rows]
        for a, (c, title) in zip(ax, COLS.items()):
            a.plot(x, [float(r[c]) if r[c] not in ("", "nan") else float("nan") for r in rows], lw=1, label=name)
            a.set_title(title)
            a.set_xlabel("env steps of the run (M)")
            a.grid(alpha=0.3)
    ax[0].legend()
    fig.tight_layout()
    fig.savefig(out, dpi=90)


def main() -> None:
    plot(RUNS, HERE / "train.png")


if __name__ == "__main__":
    main()
