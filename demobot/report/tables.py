"""Table 3 and the per-ablation tables: rows of text, as markdown and rendered to PNG."""
from __future__ import annotations

import io
import math

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from demobot.report import names

DASH = "—"


def table3_rows(numbers: dict) -> tuple[list[str], list[list[str]], list[str]]:
    """(header, rows, footnotes): one column per task, the cells "k/N" (mean over seeds of eval sub-goals)."""
    tasks = numbers["tasks"]
    header = [""] + [f"{names.task_name(t)} ({t})" for t in tasks]
    rows, notes = [], []
    for label, ablation, stand_in in names.TABLE3_ROWS:
        row = [label]
        for t in tasks:
            cell = numbers["table3"][t][label]
            mark = " *" if cell["stand_in"] else ""
            row.append(cell["text"] + mark)
            if cell["stand_in"]:
                notes.append(f"* {t}: no `{ablation}` run evaluated; the `{cell['ablation']}` run is shown "
                             f"(it switches the same settings, conf/ablation/{cell['ablation']}.yaml)")
        rows.append(row)
    return header, rows, notes


def ablation_rows(numbers: dict, task: str) -> tuple[list[str], list[list[str]]]:
    """One row per ablation: seeds, final training sub-goals, eval sub-goals and success, steps to k."""
    n_sub = numbers["sub_goals"][task]
    header = ["ablation", "name", "seeds (trained/eval)", "final sub-goals (train)", "eval sub-goals", "eval success",
              "env steps"] + [f"steps to {k}" for k in range(1, (n_sub or 0) + 1)]
    rows = []
    for ablation, a in numbers["ablations"][task].items():
        rows.append([ablation, a["name"], f"{len(a['seeds_trained'])}/{len(a['seeds_evaluated'])}",
                     pm(a["final"]["mean"], a["final"]["std"]), pm(a["eval"]["mean"], a["eval"]["std"]),
                     percent(a["eval"]["success_rate"]), steps(a["env_steps"]) if a["seeds_trained"] else DASH]
                    + [steps(a["steps_to"][str(k)]) for k in range(1, (n_sub or 0) + 1)])
    return header, rows


def markdown(header: list[str], rows: list[list[str]], bold_row: str | None = None) -> str:
    def line(cells):
        return "| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |"

    body = [line([f"**{c}**" if c != DASH and r[0] == bold_row else c for c in r]) for r in rows]
    return "\n".join([line(header), "|" + "---|" * len(header), *body]) + "\n"


def table_png(header: list[str], rows: list[list[str]], title: str, bold_row: str | None = None) -> bytes:
    # about 0.075 inch per character at font size 8; bbox_inches="tight" trims what is left over
    width = max(3.0, 0.075 * sum(max(len(str(r[i])) for r in [header, *rows]) + 2 for i in range(len(header))))
    fig = Figure(figsize=(width, 0.6 + 0.25 * (len(rows) + 1)))
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    ax.axis("off")
    ax.set_title(title, fontsize=10)
    if rows:
        t = ax.table(cellText=rows, colLabels=header, loc="center", cellLoc="center")
        t.auto_set_font_size(False)
        t.set_fontsize(8)
        t.auto_set_column_width(range(len(header)))
        for (r, _), cell in t.get_celld().items():
            if r == 0 or (bold_row and r > 0 and rows[r - 1][0] == bold_row):
                cell.set_text_props(fontweight="bold")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=150, bbox_inches="tight", pad_inches=0.1)
    return buf.getvalue()


def pm(mean: float, std: float) -> str:
    return f"{mean:.2f} ± {std:.2f}" if math.isfinite(mean) else DASH


def percent(x: float) -> str:
    return f"{100 * x:.0f} %" if math.isfinite(x) else DASH


def steps(v) -> str:
    """Environment steps, short: 480, 12.3k, 4.1M, 1.2B."""
    if v is None or not math.isfinite(v):
        return DASH
    for unit, scale in (("B", 1e9), ("M", 1e6), ("k", 1e3)):
        if v >= scale:
            return f"{v / scale:.3g}{unit}"
    return f"{v:.0f}"
