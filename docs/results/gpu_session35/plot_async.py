"""Session 35's async figure (``async.png`` beside this file, or OUT=<png>): the goal threshold and the training
episodes' sub-goals per iteration, for session 34's async call (no settle, policy lost) and this session's (sync's
``settle=11``, ``min_iterations=11``), both warm starts from 121 at 16,384 worlds, read from their metrics.csv.
Prints the iterations at which the threshold changed.

    python docs/results/gpu_session35/plot_async.py
"""
import os
from pathlib import Path

import numpy as np

from demobot.report.collect import read_columns

HERE = Path(__file__).resolve().parent
RUNS = {  # label: metrics.csv
    "session 34 (no settle)": HERE.parent / "gpu_session34/async/metrics.csv",
    "session 35 (settle 11, min_iterations 11)": HERE / "async/metrics.csv",
}


def main() -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.2))
    for i, (label, path) in enumerate(RUNS.items()):
        rows = read_columns(path, columns=("iteration", "curriculum/delta_goal", "subgoals_reached"))
        it = np.array([r["iteration"] for r in rows])
        th = np.array([r.get("curriculum/delta_goal", np.nan) for r in rows]) * 100
        sub = np.array([r.get("subgoals_reached", np.nan) for r in rows])
        changes = [(int(it[j]), round(float(th[j]), 2)) for j in range(1, len(th)) if th[j] != th[j - 1]]
        print(f"{label}: iterations {int(it[0])}-{int(it[-1])}, threshold changes (iteration, cm): {changes}")
        left.step(it, th, where="post", color=f"C{i}", label=label)
        ok = np.isfinite(sub)
        right.plot(it[ok], sub[ok], color=f"C{i}", lw=1, label=label)
    left.set(xlabel="iteration", ylabel="delta_goal (cm)", title="async's goal threshold from 121 (H200, 16,384 worlds)")
    left.legend(fontsize=8)
    right.set(xlabel="iteration", ylabel="sub-goals of 11 (ending episodes)", title="training episodes' sub-goals",
              ylim=(0, 11))
    right.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    out = Path(os.environ.get("OUT", HERE / "async.png"))
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
