"""Session 35's figure (``insert_ab.png`` beside this file, or OUT=<png>): the sync A/B from 9,439 (plain ``$X7``
against ``$X7`` with the insert's switch blended) on ``insert_worlds.py``'s 64 trials at 1 cm. Left, the closest
lateral offset of the peg's end at the top face (cumulative); middle, the tilt at that step; right, the deepest the
end got into the hole against the time into the insert at that step. Prints the counts the README quotes (of the
values as printed, as session 34 counted).

    python docs/results/gpu_session35/plot_ab.py
"""
import os
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "gpu_session34"))
from plot_insert import at_closest, closest_at_top, when_and_how_deep  # noqa: E402

RUNS = {  # label: insert_worlds.py's output
    "9,439 (session 34)": HERE.parent / "gpu_session34/precision/insert_worlds_9439_1cm.txt",
    "9,567 ($X7, 128 it)": HERE / "precision/insert_worlds_9567_1cm.txt",
    "9,546 ($X7 + blend into insert, 107 it)": HERE / "precision/insert_worlds_9546_blend_1cm.txt",
}


def main() -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, mid, right) = plt.subplots(1, 3, figsize=(17, 4.5))
    for i, (label, path) in enumerate(RUNS.items()):
        v, tilt, a = np.sort(closest_at_top(path)), at_closest(path)[:, 1], when_and_how_deep(path)
        q = np.percentile(v, [25, 50, 75])
        deep = np.nan_to_num(a[:, 2], nan=-2.0)
        print(f"{label}: {len(v)} at the top face, closest quartiles {q[0]:.1f} / {q[1]:.1f} / {q[2]:.1f} mm, under 1 mm "
              f"{int((v < 1).sum())}; tilt there median {np.median(tilt):.1f} deg, past 20 deg {int((tilt > 20).sum())}; "
              f"deepest median {np.median(deep):.1f} mm, past 10 mm {int((deep > 10).sum())}")
        left.step(v, np.arange(1, len(v) + 1) / len(v), where="post", label=label, color=f"C{i}")
        mid.hist(tilt, bins=np.arange(0, 42, 2), histtype="step", lw=1.5, label=label, color=f"C{i}")
        right.scatter(a[:, 1], deep, s=14, alpha=0.7, label=label, color=f"C{i}")
    left.axvline(1.0, color="k", ls=":", lw=1)
    left.set(xlim=(0, 10), xlabel="closest lateral offset of the peg's end at the top face (mm)",
             ylabel="fraction of trials that got there", title="sync insert at delta_goal 1 cm, 64 trials (CPU MuJoCo)")
    left.legend(fontsize=8, loc="lower right")
    mid.set(xlabel="peg tilt at that closest step (deg)", ylabel="trials", title="how the peg stood there")
    mid.legend(fontsize=8, loc="upper left")
    right.axhline(0.0, color="k", ls=":", lw=1)
    right.set(xlabel="time into the insert at the closest step (s)", ylabel="deepest the end got into the hole (mm)",
              title="whether it went in (the goal: ~39 mm)")
    right.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    out = Path(os.environ.get("OUT", HERE / "insert_ab.png"))
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
