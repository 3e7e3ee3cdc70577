"""A CPU A/B's metrics.csv per block of iterations: each listed segment's completions / attempts, the thresholds at the
block's end, the mean of the listed reward terms, and the largest ppo/kl_before_update and ppo/obs_z_max. KEEP=<file>
also writes the columns it read (a small copy for the repository).

    [BLOCK=50] [SEGMENTS=align,insert] [TERMS=goal_relative,goal_axis] [KEEP=out.csv] \\
        python docs/results/single_insert_session42/summarize.py <metrics.csv>
"""
import csv
import math
import os
import sys


def main() -> None:
    rows = list(csv.DictReader(open(sys.argv[1])))
    block = int(os.environ.get("BLOCK", "50"))
    segs = os.environ.get("SEGMENTS", "align,insert").split(",")
    terms = [t for t in os.environ.get("TERMS", "goal_relative,goal_axis").split(",") if f"reward/{t}" in rows[0]]
    ths = [k for k in rows[0] if k.startswith("curriculum/")]
    stats = [k for k in ("ppo/kl_before_update", "ppo/obs_z_max", "faults/blowup", "faults/max_qvel") if k in rows[0]]
    keep = ["iteration", "subgoals_reached"] + [f"segment/{s}_{x}" for s in segs for x in ("success_rate", "attempts")] \
        + [f"reward/{t}" for t in terms] + ths + stats

    def num(x):
        try:
            return float(x)
        except (TypeError, ValueError):
            return math.nan

    print(f"{sys.argv[1]}: {len(rows)} iterations, {rows[0]['iteration']}-{rows[-1]['iteration']}")
    for lo in range(0, len(rows), block):
        b = rows[lo:lo + block]
        out = []
        for s in segs:
            att = sum(num(r[f"segment/{s}_attempts"]) for r in b)
            ok = sum(num(r[f"segment/{s}_success_rate"]) * num(r[f"segment/{s}_attempts"]) for r in b)
            out.append(f"{s} {ok:.0f}/{att:.0f}")
        sub = [num(r["subgoals_reached"]) for r in b if not math.isnan(num(r["subgoals_reached"]))]
        out.append(f"sub-goals {sum(sub) / max(len(sub), 1):.2f}")
        out += [f"{k.split('/')[1]} {100 * num(b[-1][k]):.2f} cm" if "rot" not in k else f"{k.split('/')[1]} {num(b[-1][k]):.2f} rad"
                for k in ths]
        out += [f"{t} {sum(num(r[f'reward/{t}']) for r in b) / len(b):.3f}" for t in terms]
        out += [f"max {k.split('/')[1]} {max(num(r[k]) for r in b):.3g}" for k in stats]
        print(f"  {b[0]['iteration']}-{b[-1]['iteration']}: " + "; ".join(out))
    if os.environ.get("KEEP"):
        with open(os.environ["KEEP"], "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(keep)
            for r in rows:
                w.writerow([r.get(k, "") for k in keep])


if __name__ == "__main__":
    main()
