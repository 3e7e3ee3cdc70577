"""The study's report: ``python -m demobot.report <sweep folder>`` -> figure 6, table 3, per-ablation tables.

Reads what the jobs of a Hydra sweep left (``<sweep>/<task>/<ablation>/seed<N>/``: metrics.csv,
train_summary.json, eval.json, rollout.mp4, FAILED) and works on a partial sweep, listing what is missing.
Files: collect (find and read jobs), missing (what a partial sweep lacks), curves (seed curves on a
common grid), numbers (every number of the report), figure, tables, document (report.md), build, __main__.
"""
from demobot.report.build import build_report

__all__ = ["build_report"]
