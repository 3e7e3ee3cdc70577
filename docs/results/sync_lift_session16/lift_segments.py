"""Per-iteration lift counts of a sync training run, from its metrics.csv (session 15's run_c_lift_segments.csv
has the same columns):

    python docs/results/sync_lift_session16/lift_segments.py <run>/metrics.csv > lift_segments.csv

lift_started / lift_completed: grasp-and-lift segments that ended in the iteration, and how many met the
lift; align_started: goal segments that ended (a world only gets there by completing the lift); the dense lift
reward per step (the plug-in `lift_progress`, or session 15's built-in `lift` where that ran). Prints a
summary (totals, the iterations with completions, align segments ended and, where the file has
goal_success_rate, completed) to stderr.
"""
import csv
import sys


def _num(x: str) -> float:
    return float(x) if x not in ("", None) else 0.0


def main() -> None:
    with open(sys.argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    out = csv.writer(sys.stdout)
    out.writerow(["iteration", "env_steps", "lift_started", "lift_completed", "align_started",
                  "reward_lift_progress_per_step", "grasp_reward_per_step"])
    started = completed = aligns = aligned = 0
    hits = []
    for r in rows:
        n = _num(r["grasp_and_lift_attempts"])
        done = round(n * _num(r["grasp_and_lift_success_rate"]))
        started, completed = started + int(n), completed + done
        g = _num(r["goal_attempts"])
        aligns += int(g)
        aligned += round(g * _num(r.get("goal_success_rate") or "")) if g else 0
        if done:
            hits.append(int(r["iteration"]))
        out.writerow([r["iteration"], r["env_steps"], int(n), done, int(_num(r["goal_attempts"])),
                      round(_num(r.get("reward/lift_progress") or r.get("reward/lift", "")), 4), round(_num(r["reward/grasp"]), 4)])
    span = f"iterations {hits[0]}-{hits[-1]}" if hits else "none"
    print(f"{len(rows)} iterations ({rows[0]['iteration']}-{rows[-1]['iteration']}): {started} lift segments, "
          f"{completed} completed in {len(hits)} iterations ({span}); {aligns} align segments"
          + (f", {aligned} completed" if "goal_success_rate" in rows[0] else ""), file=sys.stderr)


if __name__ == "__main__":
    main()
