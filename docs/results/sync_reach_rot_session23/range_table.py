"""Session 23's runs in 1M-step bins: reach segments completed / ended, lift segments ended per iteration and
completed, rollout means past the residual clip, grasp and dense lift reward per step, delta_reach_rot.

    python docs/results/sync_reach_rot_session23/range_table.py [metrics_X.csv ...]   # default: all here
"""
import csv
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
BIN = 1_000_000


def table(path: Path) -> str:
    rows = list(csv.DictReader(open(path, newline="")))
    bins: dict[int, list[dict]] = {}
    for r in rows:
        bins.setdefault(int(float(r["env_steps"])) // BIN, []).append(r)

    def f(r, k):
        v = r.get(k, "")
        return float(v) if v not in ("", "nan") else 0.0

    out = [f"{path.name}: iterations {rows[0]['iteration']}-{rows[-1]['iteration']}",
           "| env steps | reach completed / ended | lift ended per iteration | lift completed | means past the clip "
           "| grasp reward per step | dense lift reward per step | delta_reach_rot (rad) |", "|---|---|---|---|---|---|---|---|"]
    for b, rs in sorted(bins.items()):
        n = len(rs)
        reach_end = sum(f(r, "reach_attempts") for r in rs)
        reach_ok = sum(f(r, "reach_attempts") * f(r, "reach_success_rate") for r in rs)
        lift_end = sum(f(r, "grasp_and_lift_attempts") for r in rs)
        lift_ok = sum(f(r, "grasp_and_lift_attempts") * f(r, "grasp_and_lift_success_rate") for r in rs)
        rot = rs[-1].get("curriculum/delta_reach_rot") or "-"
        rot = f"{float(rot):.2f}" if rot != "-" else rot
        out.append(f"| {b}-{b + 1}M ({n} it) | {100 * reach_ok / max(reach_end, 1):.1f} % | {lift_end / n:.2f} | "
                   f"{lift_ok:.0f} of {lift_end:.0f} | {100 * sum(f(r, 'ppo/beyond_bound') for r in rs) / n:.1f} % | "
                   f"{sum(f(r, 'reward/grasp') for r in rs) / n:.3f} | {sum(f(r, 'reward/lift_progress') for r in rs) / n:.3f} | {rot} |")
    return "\n".join(out)


if __name__ == "__main__":
    paths = [Path(p) for p in sys.argv[1:]] or sorted(HERE.glob("metrics_*.csv"))
    print("\n\n".join(table(p) for p in paths))
