"""At what delta_goal would align have completed? From trace_align.py's TRACE_JSON files: per world that
started align, the smallest over the segment's steps of the larger of the two objects' d_goal (both must
be within the threshold at the same step, SubGoals.reached), and how many worlds that completes at
each threshold (learning_log.md, session 21).

    python docs/results/sync_align_session21/align_threshold.py TRACE.json.gz [TRACE2.json.gz ...]
"""
import gzip
import json
import sys

import numpy as np

THRESHOLDS_CM = (5.0, 7.5, 10.0, 12.5, 15.0)


def both_within(path: str) -> dict[str, float]:
    """world -> min over steps of max over objects d_goal (cm)."""
    with (gzip.open if path.endswith(".gz") else open)(path, "rt") as f:
        worlds = json.load(f)["worlds"]
    return {w: float(np.asarray(v["d_goal_cm"]).max(1).min()) for w, v in worlds.items() if v["d_goal_cm"]}


def main(*paths: str) -> None:
    print("trace | worlds in align | min over steps of max(d_goal) (cm): median, min | completed at "
          + ", ".join(f"{t:g}" for t in THRESHOLDS_CM) + " cm")
    for p in paths:
        m = both_within(p)
        v = np.asarray(list(m.values()))
        counts = ", ".join(str(int((v < t).sum())) for t in THRESHOLDS_CM)
        print(f"{p} | {len(v)} | {np.median(v):.1f}, {v.min():.1f} | {counts}")


if __name__ == "__main__":
    main(*sys.argv[1:])
