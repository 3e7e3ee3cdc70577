"""Is the post base lost in pre_insert because the contact solver does not converge? Session 12's best
open-loop residual (0.1 rad for 0.3 s, then 0.15) with the default solver, with 5x the iterations, and
with half the timestep (twice the substeps, the same 50-Hz control).

    python docs/results/sync_hold_session13/solver_check.py <processed>
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sync_grasp_session12"))
from two_step_squeeze import run  # noqa: E402

if __name__ == "__main__":
    for extra in ([], ["+task.physics={iterations:50,ls_iterations:50}"],
                  ["+task.physics={timestep:0.0025}", "env.decimation=8"]):
        print(extra or "default (10 iterations, 20 line-search, 5 ms)", run(sys.argv[1], extra, 0.1, 0.3, 0.15), flush=True)
