"""The README's training table: means over the iterations in each env-step range of a run's metrics
(reach rate, lift segments ended per iteration, lift segments completed / ended, sub-goals, grasp and dense
lift reward per step), as markdown rows.

    python docs/results/sync_lift_session18/range_table.py [metrics_columns.csv [edges]]
    # defaults: run H's session-18 file beside this one and its ranges; edges in M steps, e.g. 13.64,15,16
"""
import math
import sys
from pathlib import Path

from demobot.report.collect import read_columns

EDGES_M = (6.92, 8, 9, 10, 11, 12, 13, 13.65)
COLUMNS = ("env_steps", "reach_success_rate", "grasp_and_lift_attempts", "grasp_and_lift_success_rate",
           "subgoals_reached", "reward/grasp", "reward/lift_progress")


def mean(rows, key):
    v = [r[key] for r in rows if math.isfinite(r.get(key, math.nan))]
    return sum(v) / max(len(v), 1)


def main() -> None:
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent / "metrics_columns.csv"
    edges = tuple(float(x) for x in sys.argv[2].split(",")) if len(sys.argv) > 2 else EDGES_M
    rows = read_columns(path, COLUMNS)
    for lo, hi in zip(edges, edges[1:]):
        part = [r for r in rows if lo * 1e6 <= r["env_steps"] < hi * 1e6]
        if not part:
            sys.exit(f"{path}: no iterations between {lo}M and {hi}M env steps (edges {edges})")
        ended = [r.get("grasp_and_lift_attempts", 0.0) for r in part]
        done = sum(round(n * r["grasp_and_lift_success_rate"]) for n, r in zip(ended, part) if n)
        print(f"| {lo}-{hi}M | {100 * mean(part, 'reach_success_rate'):.1f} % | {sum(ended) / len(part):.2f} | "
              f"{done} of {int(sum(ended)):,} | {mean(part, 'subgoals_reached'):.2f} | "
              f"{mean(part, 'reward/grasp'):.3f} | {mean(part, 'reward/lift_progress'):.2f} |")


if __name__ == "__main__":
    main()
