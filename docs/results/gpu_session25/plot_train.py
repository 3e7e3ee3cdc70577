"""Session 25's GPU run (16,384 worlds of mujoco_warp on one H100, from F1's policy) beside the same policy
trained on on the CPU (G1, 128 worlds of CPU MuJoCo, this session): per iteration, reach and lift segments
completed / ended and sub-goals reached per ended episode, against env steps since the warm start (log) and
against wall-clock minutes.

    python docs/results/gpu_session25/plot_train.py    # -> train.png beside this file
"""
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
RUNS = {"GPU: 16,384 worlds, H100": HERE / "train" / "metrics.csv",
        "CPU: 128 worlds (G1)": HERE.parent / "sync_peg_session25" / "metrics_G1.csv"}
COLS = {"reach_success_rate": "reach completed / ended", "grasp_and_lift_success_rate": "lift completed / ended",
        "subgoals_reached": "sub-goals per ended episode (of 5)"}


def load(path: Path) -> dict:
    rows = list(csv.DictReader(open(path)))
    first, prev, wall, out = float(rows[0]["env_steps"]), None, 0.0, {"steps": [], "minutes": []}
    for r in rows:
        steps = float(r["env_steps"])
        wall += (steps - prev) / float(r["fps/env_steps_per_s"]) if prev is not None else 0.0
        prev = steps
        out["steps"].append(max(steps - first, 1.0) / 1e6)
        out["minutes"].append(wall / 60)
        for c in COLS:
            out.setdefault(c, []).append(float(r[c]) if r[c] not in ("", "nan") else float("nan"))
    return out


def main() -> None:
    data = {k: load(p) for k, p in RUNS.items()}
    fig, ax = plt.subplots(2, 3, figsize=(16, 8))
    for row, x, label in ((ax[0], "steps", "env steps since the warm start (M, log)"),
                          (ax[1], "minutes", "wall-clock minutes of training")):
        for a, (c, title) in zip(row, COLS.items()):
            for name, d in data.items():
                a.plot(d[x], d[c], label=name, lw=1)
            a.set_xlabel(label)
            a.set_title(title)
            if x == "steps":
                a.set_xscale("log")
                a.set_xlim(left=0.1)
            a.grid(alpha=0.3)
    ax[0][0].legend()
    fig.tight_layout()
    fig.savefig(HERE / "train.png", dpi=90)


if __name__ == "__main__":
    main()
