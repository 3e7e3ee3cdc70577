"""The table of this session's CPU runs from run H's 19.73M checkpoint: per range of iterations, reach and
lift segments completed, align segments ended and completed, the PPO's KL, and ppo/beyond_bound (the share
of the rollout's action means past the residual clip), from each run's metrics (columns as in
metrics_<run>.csv here; a run's full metrics.csv works too).

    python docs/results/sync_align_session20/compare_runs.py EDGES NAME=metrics.csv ...
    e.g. 8674,8724,8900,9100,9300,9462 H=metrics_H.csv I=metrics_I.csv J=metrics_J.csv K=metrics_K.csv
"""
import csv
import sys


def _f(r: dict, k: str) -> float:
    v = r.get(k)
    return float(v) if v not in (None, "") else 0.0


def _done(r: dict, stage: str) -> int:
    return round(_f(r, f"{stage}_attempts") * _f(r, f"{stage}_success_rate"))


def row(name: str, rows: list[dict], lo: int, hi: int) -> str | None:
    sel = [r for r in rows if lo < int(r["iteration"]) <= hi]
    if not sel:
        return None
    tot = {s: (sum(_done(r, s) for r in sel), sum(_f(r, f"{s}_attempts") for r in sel))
           for s in ("reach", "grasp_and_lift", "goal")}
    bb = [_f(r, "ppo/beyond_bound") for r in sel if r.get("ppo/beyond_bound") not in (None, "")]
    cells = [f"{c} of {a:.0f} ({100 * c / max(a, 1):.0f} %)" for c, a in tot.values()]
    return (f"| {name} | {lo + 1}-{int(sel[-1]['iteration'])} | " + " | ".join(cells)
            + f" | {sum(_f(r, 'ppo/kl') for r in sel) / len(sel):.4f} | "
            + (f"{100 * sum(bb) / len(bb):.1f} %" if bb else "not logged") + " |")


def main(edges: str, *runs: str) -> None:
    cuts = [int(x) for x in edges.split(",")]
    print("| run | iterations | reach completed | lift completed | align completed | KL | means past the clip |")
    print("|---|---|---|---|---|---|---|")
    for spec in runs:
        name, _, path = spec.partition("=")
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        for lo, hi in zip(cuts, cuts[1:]):
            line = row(name, rows, lo, hi)
            if line:
                print(line)


if __name__ == "__main__":
    main(*sys.argv[1:])
