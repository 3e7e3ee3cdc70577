"""Session 34's figure (``insert.png`` beside this file, or OUT=<png>): left, the insert's closest lateral offset of
the peg's lower end at the hole's top face over 64 randomized trials, one cumulative curve per policy, read from
``insert_worlds.py``'s text outputs; middle, for the trials that got there, when in the insert that closest step
came against how deep the end then got into the hole (the outputs with those columns, session 34's); right, the
``goal_relative`` reward (per step, scaled) and the goal rate per
iteration of this session's sync run, read from its metrics.csv with the report's readers. Prints the quartiles and
how many trials came under 1 and 2 mm (of the values as printed, to 0.1 mm; session 32 counted the same way).

    python docs/results/gpu_session34/plot_insert.py
"""
import os
import re
from pathlib import Path

import numpy as np

from demobot.report.collect import read_columns
from demobot.report.curves import seed_curve

HERE = Path(__file__).resolve().parent
RUNS = {  # label: insert_worlds.py's output
    "8,762 (old prior, session 30)": HERE / "precision/insert_worlds_8762_oldprior_1cm.txt",
    "9,182 (smoothed prior, session 32)": HERE.parent / "gpu_session32/precision/insert_worlds_9182_1cm.txt",
    "9,439 (+ goal_relative, session 34)": HERE / "precision/insert_worlds_9439_1cm.txt",
}
# a world's line: "  id | sub-goals | lateral, height, tilt | closest lateral at the top face | goal_relative ..."
ROW = re.compile(r"^\s*\d+ \| \d \| .*? \|\s+(\S+) \|")


def closest_at_top(path: Path) -> np.ndarray:
    """The closest lateral offsets (mm) of the trials whose peg came down to the top face."""
    vals = [float(m.group(1)) for line in path.read_text().splitlines() if (m := ROW.match(line))]
    if not vals:
        raise SystemExit(f"{path}: no world rows (not insert_worlds.py's output?)")
    v = np.asarray(vals)
    return v[np.isfinite(v)]


def at_closest(path: Path) -> np.ndarray:
    """[trial, (closest lateral mm, tilt deg, time into the insert s, deepest mm)] of the trials that got to the top
    face; empty for an output without those columns."""
    # session 34's sixth column: "tilt, time into the insert, deepest" at that closest step (session 32's have five)
    rows = [(float(m.group(1)), *map(float, line.split("|")[5].split(","))) for line in path.read_text().splitlines()
            if (m := ROW.match(line)) and len(line.split("|")) == 6]
    a = np.asarray(rows).reshape(-1, 4)
    return a[np.isfinite(a[:, 0])]


def when_and_how_deep(path: Path) -> np.ndarray:
    """[trial, (closest lateral mm, time into the insert s, deepest mm)]: ``at_closest`` without the tilt."""
    return at_closest(path)[:, [0, 2, 3]]


def main() -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, mid, right) = plt.subplots(1, 3, figsize=(17, 4.5))
    for label, path in RUNS.items():
        v = np.sort(closest_at_top(path))
        q = np.percentile(v, [25, 50, 75])
        print(f"{label}: {len(v)} at the top face, quartiles {q[0]:.1f} / {q[1]:.1f} / {q[2]:.1f} mm, "
              f"under 1 mm {int((v < 1).sum())}, under 2 mm {int((v < 2).sum())}")
        left.step(v, np.arange(1, len(v) + 1) / len(v), where="post", label=label)
        a = when_and_how_deep(path)
        if len(a):
            line = mid.scatter(a[:, 1], np.nan_to_num(a[:, 2], nan=-2.0), s=14, label=label, alpha=0.7)
            line.set_color(left.get_lines()[-1].get_color())
    left.axvline(1.0, color="k", ls=":", lw=1)
    left.text(1.05, 0.03, "1 mm clearance", fontsize=8)
    left.set(xlim=(0, 15), xlabel="closest lateral offset of the peg's end at the top face (mm)",
             ylabel="fraction of trials that got there", title="the insert at delta_goal 1 cm, 64 trials")
    left.legend(fontsize=8, loc="lower right")
    mid.axhline(0.0, color="k", ls=":", lw=1)
    mid.set(xlabel="time into the insert at the closest step (s)", ylabel="deepest the end got into the hole (mm)",
            title="when the end came over the hole, and whether it went in")
    mid.legend(fontsize=8, loc="upper right")

    rows = read_columns(HERE / "sync/metrics.csv", columns=("iteration", "env_steps", "reward/goal_relative",
                                                            "goal_success_rate"))
    it = np.array([r["iteration"] for r in rows])
    rel = np.array([r.get("reward/goal_relative", np.nan) for r in rows])
    right.plot(it, rel, color="C2", label="goal_relative reward per step")
    right.set(xlabel="iteration", ylabel="goal_relative (scaled, per step)", title="sync from 9,182 with $X7 (H200)")
    twin = right.twinx()
    _, rate = seed_curve(rows, smooth=11, y="goal_success_rate")
    twin.plot(it[np.isfinite([r.get("goal_success_rate", np.nan) for r in rows])], rate, color="C3",
              label="goal rate (11-iteration mean)")
    twin.set_ylim(0, 1)
    twin.set_ylabel("goal rate at delta_goal 0.82 cm")
    lines = right.get_lines() + twin.get_lines()
    right.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc="lower right")
    fig.tight_layout()
    out = Path(os.environ.get("OUT", HERE / "insert.png"))
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
