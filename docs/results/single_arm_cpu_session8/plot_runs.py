"""Training curves of several single_one_step CPU runs side by side: sub-goals of ended episodes from s0
(rolling mean over 100 iterations) and iterations paying the lift bonus (rolling share), against env steps.

    python docs/results/single_arm_cpu_session8/plot_runs.py OUT.png LABEL=metrics.csv [LABEL=metrics.csv ...]
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rolling(xs, w=100):
    out, acc = [], []
    for x in xs:
        acc.append(x)
        acc = acc[-w:]
        good = [a for a in acc if not math.isnan(a)]
        out.append(sum(good) / len(good) if good else math.nan)
    return out


def main(out, runs):
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
    for spec in runs:
        label, path = spec.split("=", 1)
        rows = list(csv.DictReader(open(path)))
        steps = [float(r["env_steps"]) / 1e6 for r in rows]
        sub = [float(r["subgoals_reached"]) if r["subgoals_reached"] not in ("", "nan") else math.nan for r in rows]
        lift = [1.0 if float(r["reward/lift_bonus"]) > 0 else 0.0 for r in rows]
        a.plot(steps, rolling(sub), label=label)
        b.plot(steps, rolling(lift), label=label)
    a.set(xlabel="env steps (M)", ylabel="sub-goals reached (of 5), rolling 100 it.", title="single_one_step, CPU, 64 worlds")
    b.set(xlabel="env steps (M)", ylabel="share of iterations paying B_lift", title="lift bonus")
    a.legend(fontsize=8)
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
