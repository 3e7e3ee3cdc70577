"""How long a warm start's fresh worlds stay in lockstep, from a run's metrics.csv: per window of WINDOW
iterations (default 22, two of sync's goal-segment timeouts), the spread of episodes ended per iteration
(coefficient of variation), the goal rate pooled over the window (completed / ended, weighted by segments) and
the largest single-iteration rate, with the goal threshold at the window's end; and a figure of the same three
per iteration (``lockstep.png`` beside the csv, or OUT=<png>).

    [WINDOW=22] [OUT=<png>] python docs/results/gpu_session32/lockstep.py docs/results/gpu_session32/sync/metrics.csv
"""
import csv
import os
import statistics as st
import sys
from pathlib import Path


def main() -> None:
    path = Path(sys.argv[1])
    rows = list(csv.DictReader(path.open()))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    w = int(os.environ.get("WINDOW", "22"))
    col = {k: [float(r[k] or "nan") for r in rows] for k in (
        "iteration", "episodes", "goal_attempts", "goal_success_rate", "curriculum/delta_goal")}
    print("| iterations | episodes/iteration: mean, CV | goal rate pooled | largest single | delta_goal |")
    print("|---|---|---|---|---|")
    for a in range(0, len(rows), w):
        s = slice(a, a + w)
        eps, n, g = col["episodes"][s], col["goal_attempts"][s], col["goal_success_rate"][s]
        pooled = sum(x * y for x, y in zip(g, n)) / max(1.0, sum(n))
        print(f"| {col['iteration'][s][0]:.0f}-{col['iteration'][s][-1]:.0f} | {st.mean(eps):.0f}, "
              f"{st.pstdev(eps) / st.mean(eps):.2f} | {pooled:.3f} | {max(g):.2f} | "
              f"{100 * col['curriculum/delta_goal'][s][-1]:.2f} cm |")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    it = col["iteration"]
    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    ax[0].plot(it, [100 * d for d in col["curriculum/delta_goal"]], drawstyle="steps-post")
    ax[0].set_ylabel("delta_goal (cm)")
    ax[1].plot(it, col["goal_success_rate"], ".", ms=3)
    ax[1].axhline(0.7, ls="--", c="g", lw=0.8, label="promote_at")
    ax[1].axhline(0.2, ls="--", c="r", lw=0.8, label="demote_at")
    ax[1].set_ylabel("goal rate, one iteration")
    ax[1].legend(loc="lower right", fontsize=8)
    ax[2].semilogy(it, col["episodes"], lw=0.8)
    ax[2].set_ylabel("episodes ended")
    ax[2].set_xlabel("iteration")
    fig.suptitle(f"{path.parent.name}: fresh worlds' lockstep after a warm start", fontsize=10)
    fig.tight_layout()
    out = Path(os.environ.get("OUT", path.with_name("lockstep.png")))
    fig.savefig(out.with_suffix(".part.png"), dpi=90)
    os.replace(out.with_suffix(".part.png"), out)  # no half-written figure under the final name
    print(f"figure: {out}")


if __name__ == "__main__":
    main()
