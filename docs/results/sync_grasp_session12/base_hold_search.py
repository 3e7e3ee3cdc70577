"""Session 11's random search over constant left-hand (and wrist) residuals, on session 12's post base, and
run on to the episode's end: does any constant residual inside the 0.25-rad clip lift the base AND hold it
through the goal segments?

    SCENE=.bench/train_sync_scene.pkl python docs/results/sync_grasp_session12/base_hold_search.py \
        <processed> N SEED out.json [overrides]

Same samples as session 11's search (`../sync_grasp_session11/base_grasp_search.py`: its ranges, its seed;
right hand +0.25), scored also by the last segment reached and how long the base stayed 30 mm or more above
the table (`play.py`).
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sync_grasp_session11"))
from base_grasp_search import main as search  # noqa: E402
from base_grasp_search import residual
from play import dwell, make, play  # noqa: E402


def run(processed: str, overrides: list[str], p: dict) -> dict:
    env, _ = make(processed, overrides)
    if p["dwell_s"] > 0:
        dwell(env, p["dwell_s"])
    a = residual(env, p).expand(env.n, -1)
    r = play(env, lambda step: a.clone())
    return {"base_lift_mm": round(1e3 * r["lift_in_lift_segment"], 1), "lift_met": r["last_segment"] >= 2,
            "last_segment": r["last_segment"], "base_in_air_s": r["base_in_air_s"], "success": r["success"]}


def main() -> None:
    search(run, rank=lambda r: (-r["last_segment"], -r["base_in_air_s"], -r["base_lift_mm"]))


if __name__ == "__main__":
    main()
