"""The GPU sync run's curve: sub-goals reached per iteration (episodes from s0) and the per-stage success
rates against environment steps, with the evals (256 randomized trials, final thresholds) and the prior's.

    python docs/results/gpu_session9/plot_sync_train.py   # -> docs/results/gpu_session9/sync_train_curve.png
"""
import csv
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).parent / "sync_train"


def column(rows, key):
    return [float(r[key]) if r[key] not in ("", "nan") else float("nan") for r in rows]


def main():
    rows = list(csv.DictReader(open(HERE / "metrics.csv")))
    steps = [s / 1e6 for s in column(rows, "env_steps")]
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(steps, column(rows, "subgoals_reached"), label="sub-goals reached (train, episodes from s0)", lw=1.5)
    for key, label in (("reach_success_rate", "reach segments completed"),
                       ("grasp_and_lift_success_rate", "grasp-and-lift segments completed")):
        ax.plot(steps, column(rows, key), label=label, lw=1, alpha=0.7)
    evals = [(json.load(open(HERE / f"train_summary_phase{p}.json"))["env_steps"] / 1e6,
              json.load(open(HERE / f"eval{p}_final.json"))["subgoals_reached_mean"]) for p in (1, 2)]
    ax.plot(*zip(*evals), "ko", label="eval, 256 randomized trials (final thresholds)")
    prior = json.load(open(HERE / "prior_only_final.json"))["subgoals_reached_mean"]
    ax.axhline(prior, color="r", ls="--", label=f"prior replay (prior_only) eval: {prior:.2f}")
    ax.set_xlabel("environment steps (M); 4,096 worlds, one H100")
    ax.set_ylabel("sub-goals (of 5) / success rate")
    ax.set_title("sync, mujoco_warp, 9.5 min of training (2 device calls)")
    ax.legend(fontsize=7, loc="upper left")
    ax.set_ylim(-0.05, 1.25)
    fig.tight_layout()
    fig.savefig(HERE.parent / "sync_train_curve.png", dpi=120)


if __name__ == "__main__":
    main()
