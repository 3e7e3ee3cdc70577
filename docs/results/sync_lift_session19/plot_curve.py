"""Run H over sessions 18 and 19: session 14's CPU run of the full method (0-6.92M steps, table 2's rewards,
64 worlds), run H from it with randomized initial poses and the dense lift reward (128 worlds, session 18)
and run H resumed in session 19 (``train.resume``), drawn as session 18's figure draws them.

    python docs/results/sync_lift_session19/plot_curve.py   # -> curve.png beside this file
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "sync_lift_session18"))
from plot_curve import COLUMNS, TITLE, plot  # noqa: E402  (session 18's figure)

from demobot.report.collect import read_columns  # noqa: E402

session14 = read_columns(HERE.parent / "train_sync_cpu_session14" / "metrics_columns.csv", COLUMNS)
resumed = read_columns(HERE / "metrics_columns.csv", COLUMNS)
run_h = read_columns(HERE.parent / "sync_lift_session18" / "metrics_columns.csv", COLUMNS) + resumed
resumed_at = resumed[0]["env_steps"] / 1e6
plot([("session 14 (table 2, 64 worlds)", session14), ("run H (+ dense lift reward, 128 worlds)", run_h)],
     HERE / "curve.png", TITLE, marks=[(resumed_at, "session 19 resumes run H")])
