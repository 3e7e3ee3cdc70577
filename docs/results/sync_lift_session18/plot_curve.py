"""Session 14's CPU run of the full method (0-6.92M steps, table 2's rewards, 64 worlds) and run H, its
continuation with randomized initial poses and the dense lift reward (128 worlds): reach and lift per
segment against environment steps (means over 50 iterations), lift segments completed per 100 iterations
and the dense lift reward per step.

    python docs/results/sync_lift_session18/plot_curve.py   # -> curve.png beside this file
"""
import math
from pathlib import Path

import matplotlib

from demobot.report.collect import read_columns
from demobot.report.curves import seed_curve

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
RUNS = (("session 14 (table 2, 64 worlds)", HERE.parent / "train_sync_cpu_session14" / "metrics_columns.csv"),
        ("run H (+ dense lift reward, 128 worlds)", HERE / "metrics_columns.csv"))
COLUMNS = ("env_steps", "reach_success_rate", "subgoals_reached", "grasp_and_lift_attempts",
           "grasp_and_lift_success_rate", "reward/lift_progress")


def mean_series(rows, key, k=50):
    """(env steps in M, mean of ``key`` over the last ``k`` iterations that logged it)."""
    x, y = seed_curve(rows, smooth=k, y=key)
    return x / 1e6, y


def completed_per_block(rows, block=100):
    """(env steps in M at the block's end, lift segments completed in the block of ``block`` iterations);
    per iteration as ``../sync_lift_session16/lift_segments.py`` counts them: ended x completed / ended."""
    out, count = [], 0
    for i, r in enumerate(rows, 1):
        done = r.get("grasp_and_lift_attempts", 0.0) * r.get("grasp_and_lift_success_rate", 0.0)
        count += round(done) if math.isfinite(done) else 0  # the rate is NaN where none ended
        if i % block == 0:
            out.append((r["env_steps"] / 1e6, count))
            count = 0
    return out


def plot(runs, out, title, marks=()):
    """``runs``: (label, rows) pairs, rows as ``read_columns`` gives them; ``marks``: (env steps in M, text)
    vertical lines (where a run was resumed)."""
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7.5, 6), sharex=True)
    cx = bx.twinx()
    for (label, rows), colour in zip(runs, ("tab:blue", "tab:orange", "tab:green")):
        ax.plot(*mean_series(rows, "reach_success_rate"), color=colour, lw=1.2,
                label=f"{label}: reach segments completed / ended")
        ax.plot(*mean_series(rows, "subgoals_reached"), color=colour, lw=0.8, ls="--",
                label=f"{label}: sub-goals (of 5), episodes from s0")
        blocks = completed_per_block(rows)
        if blocks:
            bx.bar([x for x, _ in blocks], [n for _, n in blocks], width=0.08, color=colour, label=label)
        if "reward/lift_progress" in rows[0]:
            cx.plot(*mean_series(rows, "reward/lift_progress"), color="grey", lw=0.9,
                    label=f"{label.split(' (')[0]}: dense lift reward per step (right axis)")
    ax.set_ylabel("rate / sub-goals")
    ax.legend(fontsize=7, loc="upper left")
    for x, text in marks:
        for axis in (ax, bx):
            axis.axvline(x, color="k", lw=0.6, ls=":")
        ax.text(x, 0.02, text, transform=ax.get_xaxis_transform(), fontsize=7, ha="right", va="bottom",
                rotation=90)
    ax.set_title(title)
    bx.set_ylabel("lift segments completed\nper 100 iterations")
    bx.set_xlabel("environment steps (M)")
    cx.set_ylabel("lift reward per step")
    h1, l1 = bx.get_legend_handles_labels()
    h2, l2 = cx.get_legend_handles_labels()
    bx.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


TITLE = "sync (post base), full method, seed 0, randomized initial poses, CPU MuJoCo"

if __name__ == "__main__":
    plot([(label, read_columns(path, COLUMNS)) for label, path in RUNS], HERE / "curve.png", TITLE)
