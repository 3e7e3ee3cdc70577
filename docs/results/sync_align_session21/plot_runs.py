"""Session 21's CPU runs side by side: goal segments completed (align, pre-insert, insert) and lift segments
completed per 50 iterations, and ppo/beyond_bound (the share of the rollout's action means past the
residual clip), from each run's metrics.csv (learning_log.md, session 21).

    FROM=9300 python docs/results/sync_align_session21/plot_runs.py OUT.png NAME=metrics.csv ...

``FROM`` (default 9300): the first iteration shown (a resumed run's metrics.csv holds its parent's rows too).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

BIN = 50  # iterations per point: one iteration ends ~5 goal segments at 128 worlds


def _col(rows: list[dict], k: str) -> np.ndarray:
    return np.array([float(r[k]) if r.get(k) not in (None, "") else 0.0 for r in rows])


def binned(rows: list[dict]) -> dict[str, np.ndarray]:
    it = _col(rows, "iteration")
    edges = np.arange(it.min() - 1, it.max() + BIN, BIN)
    idx = np.digitize(it, edges) - 1
    keep = np.bincount(idx) == BIN  # full bins only
    out = {"iteration": edges[:-1][keep] + BIN}  # the last edge lies past the last iteration: one count per bin
    for s in ("grasp_and_lift", "goal"):
        done = np.bincount(idx, _col(rows, f"{s}_attempts") * _col(rows, f"{s}_success_rate"))
        out[s] = done[keep]
    logged = np.array([r.get("ppo/beyond_bound") not in (None, "") for r in rows], dtype=float)
    with np.errstate(invalid="ignore"):  # nan where a bin has no logged value
        out["beyond"] = 100 * (np.bincount(idx, _col(rows, "ppo/beyond_bound")) / np.bincount(idx, logged))[keep]
    return out


def main(out: str, *runs: str) -> None:
    fig, ax = plt.subplots(1, 3, figsize=(15, 4))
    for spec in runs:
        name, _, path = spec.partition("=")
        with open(path, newline="") as f:
            rows = [r for r in csv.DictReader(f) if int(r["iteration"]) > int(os.environ.get("FROM", "9300"))]
        b = binned(rows)
        for a, k in zip(ax, ("goal", "grasp_and_lift", "beyond")):
            a.plot(b["iteration"], b[k], marker=".", label=name)
    for a, t in zip(ax, (f"goal segments completed per {BIN} iterations", f"lift segments completed per {BIN} iterations",
                         "rollout means past the residual clip (%)")):
        a.set_title(t, fontsize=10)
        a.set_xlabel("iteration (3,072 env steps each)")
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    main(*sys.argv[1:])
