"""Run S (session 22: the full method from scratch with today's settings) against the runs it replaces:
session 13-14's from scratch (table 2's rewards, 64 worlds, to 6.92M steps) and run H going on from it
(session 18: the dense lift reward added, 128 worlds, to 13.64M), the start of the lineage that led to
session 21's run N. Reach and lift segments completed, and ppo/beyond_bound, against environment steps
(0.5M-step bins).

    python docs/results/sync_scratch_session22/plot_scratch.py    # -> scratch.png beside this file
"""
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
RUNS = {"S: session 22 from scratch (dense lift reward, lift hold, bound loss 0.1; 128 worlds)": [HERE / "metrics_S.csv"],
        "sessions 13-14 from scratch (table 2's rewards; 64 worlds), then H (session 18: + dense lift reward; 128)":
            [HERE.parent / "train_sync_cpu_session14" / "metrics_columns.csv",
             HERE.parent / "sync_lift_session18" / "metrics_columns.csv"]}
BIN = 0.5e6  # env steps per point


def binned(paths: list[Path]) -> dict[str, np.ndarray]:
    rows = []
    for path in paths:  # one run's files in order (a run resumed elsewhere goes on in the next file)
        with open(path, newline="") as f:
            rows += list(csv.DictReader(f))
    steps = np.array([float(r["env_steps"]) for r in rows])
    per_iteration = np.diff(steps, prepend=0.0)  # env steps each iteration collected (worlds x rollout length)
    idx = (steps // BIN).astype(int)
    n = np.bincount(idx)
    keep = n > 0

    def col(k):
        return np.array([float(r[k]) if r.get(k) not in (None, "", "nan") else 0.0 for r in rows])

    out = {"x": ((np.arange(len(n)) + 0.5) * BIN / 1e6)[keep]}
    for s in ("reach", "grasp_and_lift"):
        done = np.bincount(idx, col(f"{s}_attempts") * col(f"{s}_success_rate"))
        ended = np.bincount(idx, col(f"{s}_attempts"))
        with np.errstate(invalid="ignore", divide="ignore"):
            out[s] = (100 * done / ended)[keep]
        out[s + "_per_M"] = (done / np.bincount(idx, per_iteration) * 1e6)[keep]
    if all("ppo/beyond_bound" in r for r in rows):
        out["beyond"] = 100 * (np.bincount(idx, col("ppo/beyond_bound")) / n)[keep]
    return out


def main() -> None:
    fig, ax = plt.subplots(1, 3, figsize=(15, 4))
    for name, paths in RUNS.items():
        b = binned(paths)
        ax[0].plot(b["x"], b["reach"], marker=".", label=name)
        ax[1].plot(b["x"], b["grasp_and_lift_per_M"], marker=".", label=name)
        if "beyond" in b:
            ax[2].plot(b["x"], b["beyond"], marker=".", label=name)
    for a, t in zip(ax, ("reach segments completed / ended (%)", "lift segments completed per 1M env steps",
                         "rollout means past the residual clip (%)")):
        a.set_title(t, fontsize=10)
        a.set_xlabel("environment steps (M), CPU MuJoCo")
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=6, loc="upper left")
    fig.tight_layout()
    fig.savefig(HERE / "scratch.png", dpi=90)


if __name__ == "__main__":
    main()
