"""A residual that reacts to the base: does a left-hand squeeze that tightens with the base's tilt hold the
post base past pre_insert, where session 12's open-loop two-step squeeze lost it (tilt 24 -> 63 deg)?

    SCENE=.bench/train_sync_scene.pkl python docs/results/sync_hold_session13/feedback_hold.py <processed> [overrides]

From the lift segment on, every left flexion joint gets min(CAP, FIRST + GAIN * tilt_deg), tilt = the angle
between the base's z axis and the world's (right hand 0.1 throughout, as in session 12). A policy that
observes the base's pose can do this; the grid says whether any such feedback carries the base to the
insert, i.e. whether the task is within the residual's reach (clip 0.25 rad) on this base.
"""
import itertools
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sync_grasp_session12"))
from play import make, play  # noqa: E402
from two_step_squeeze import left_flexion  # noqa: E402


def tilt_deg(quat: torch.Tensor) -> torch.Tensor:
    """[N, 4] wxyz -> [N] angle of the body's z axis from the world's z (deg)."""
    w, x, y, _ = quat.unbind(-1)
    zz = 1 - 2 * (x * x + y * y)  # R[2, 2]
    return torch.rad2deg(torch.arccos(zz.clamp(-1, 1)))


def run(processed, overrides, first: float, gain: float, cap: float) -> dict:
    env, flex = make(processed, overrides)
    flex, left = left_flexion(env, flex)
    worst = [0.0]

    def action(step):
        tilt = tilt_deg(env.reader.read().quat["base"])
        worst[0] = max(worst[0], float(tilt[0]))
        a = torch.zeros(env.n, env.nu)
        squeeze = (first + gain * tilt).clamp(max=cap)[:, None]
        a[:, flex] = torch.where(left, squeeze, torch.tensor(0.1))
        return a

    r = play(env, action)
    return {"base_lift_mm": round(1e3 * r["lift"]), "last_segment": r["last_segment"],
            "base_in_air_s": r["base_in_air_s"], "max_tilt_deg": round(worst[0]), "success": r["success"]}


def main() -> None:
    processed, overrides = sys.argv[1], sys.argv[2:]
    for gain, cap in itertools.product((0.0, 0.003, 0.006, 0.012), (0.17, 0.25)):
        if gain == 0.0 and cap == 0.25:
            continue
        print(f"first=0.1 gain={gain}/deg cap={cap}", run(processed, overrides, 0.1, gain, cap), flush=True)


if __name__ == "__main__":
    main()
