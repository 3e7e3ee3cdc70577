"""A grid of constant squeezes (every flexion joint, left and right hand apart) and finger-closing dwells
on the post base: where is the basin of squeeze 0.1 that meets the lift, and does any of it hold?

    SCENE=.bench/train_sync_scene.pkl [PER_FINGER=1] python docs/results/sync_grasp_session12/squeeze_grid.py <processed> [overrides]

Prints one line per (left squeeze, right squeeze, dwell): the base's largest lift, the last segment
reached (0 reach, 1 lift, 2 align, ...), how long the base stayed 30 mm or more above the table.
"""
import itertools
import os
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from play import dwell, make, play  # noqa: E402

FINGERS = {"index": (1, 2, 3), "middle": (5, 6, 7), "ring": (9, 10, 11), "thumb": (13, 14, 15)}


def run(processed, overrides, left, right: float, close_s: float) -> dict:
    """``left``: one squeeze for every left flexion joint, or a dict finger -> squeeze (FINGERS)."""
    env, flex = make(processed, overrides)
    if close_s > 0:
        dwell(env, close_s)
    names = env.sim.info.actuator_joint_names()
    a = torch.zeros(env.n, env.nu)
    for i in flex:
        a[:, i] = right
    for f, joints in FINGERS.items():
        for j in joints:
            a[:, names.index(f"left/joint_{j}.0")] = left[f] if isinstance(left, dict) else left
    r = play(env, lambda step: a)
    return {"base_lift_mm": round(1e3 * r["lift"]), "last_segment": r["last_segment"],
            "base_in_air_s": r["base_in_air_s"]}


def main() -> None:
    processed, overrides = sys.argv[1], sys.argv[2:]
    if os.environ.get("PER_FINGER"):  # index, middle (the low contact on the post's far face), thumb
        for i, m, t in itertools.product((0.05, 0.1), (0.1, 0.15, 0.2, 0.25), (0.05, 0.1, 0.15)):
            left = {"index": i, "middle": m, "ring": 0.0, "thumb": t}
            print(f"left={left} right=0.1 dwell_s=0", run(processed, overrides, left, 0.1, 0.0), flush=True)
        return
    for left, right, close_s in itertools.product((0.06, 0.08, 0.1, 0.12, 0.14), (0.1, 0.25), (0.0, 0.3)):
        print(f"left={left} right={right} dwell_s={close_s}", run(processed, overrides, left, right, close_s), flush=True)


if __name__ == "__main__":
    main()
