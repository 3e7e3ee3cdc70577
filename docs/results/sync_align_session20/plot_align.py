"""align.png: each traced world's align segment (trace_align.py's TRACE_JSON files, one row per file): d_goal of
the base and of the peg, and how far the left palm (the base's hand) is above where the prior's joint
targets put it, coloured by how the segment ended.

    python docs/results/sync_align_session20/plot_align.py OUT.png TRACE.json.gz[=label] ...
"""
import gzip
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"completed": "tab:green", "timeout": "tab:blue", "dropped base": "tab:red", "dropped peg": "tab:orange"}


def load(path: str) -> dict:
    with (gzip.open if path.endswith(".gz") else open)(path, "rt") as f:
        return json.load(f)


def main(out: str, *traces: str) -> None:
    if not traces:
        raise SystemExit("plot_align.py: give the output png and at least one trace json")
    fig, axes = plt.subplots(len(traces), 3, figsize=(14, 3.6 * len(traces)), squeeze=False)
    for row, spec in zip(axes, traces):
        path, _, label = spec.partition("=")
        tr = load(path)
        label = label or tr.get("checkpoint", path)
        seen = set()
        for w in tr["worlds"].values():
            c = COLOURS.get(w["outcome"], "tab:gray")
            t = [i * tr["dt"] for i in range(len(w["d_goal_cm"]))]
            kw = {"label": w["outcome"]} if w["outcome"] not in seen else {}
            seen.add(w["outcome"])
            row[0].plot(t, [x[0] for x in w["d_goal_cm"]], c=c, lw=1, **kw)
            row[1].plot(t, [x[1] for x in w["d_goal_cm"]], c=c, lw=1)
            row[2].plot(t, [x[0][2] for x in w["palm_minus_prior_cm"]], c=c, lw=1)
        for ax, title in zip(row, [f"base d_goal (cm), {label}", "peg d_goal (cm)",
                                   "left palm above the prior's (cm)"]):
            ax.set_title(title, fontsize=9)
            ax.set_xlabel("s in align")
            ax.grid(alpha=0.3)
        for ax in row[:2]:
            ax.axhline(5.0, c="k", ls="--", lw=0.8)  # the goal threshold training had got to
        row[0].legend(fontsize=8, title=f"{len(tr['worlds'])} worlds in align", title_fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(*sys.argv[1:])
