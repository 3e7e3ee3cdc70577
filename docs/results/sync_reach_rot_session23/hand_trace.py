"""A checkpoint's mean policy (ZERO=1: the prior alone) in the zero-noise sync env, world 0: every 0.1 s of
the reach and the lift, each hand's palm to its object's centre and its closest fingertip to the object's
surface (mm), each hand's summed normal force on its object (N), and each palm's turn from the demo palm's
orientation at the reach keyframe (deg).

    [ZERO=1] python docs/results/sync_reach_rot_session23/hand_trace.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path
from types import SimpleNamespace

import mujoco
import numpy as np
import torch

R = Path(__file__).resolve().parent.parent
for sub in ("sync_lift_session15", "sync_grasp_session11", "sync_grasp_session12"):
    sys.path.insert(0, str(R / sub))
from lift_trace import make  # noqa: E402
from policy_io import load_policy  # noqa: E402

from demobot.diagnostics.prior_replay import hand_forces  # noqa: E402
from demobot.envs.subgoals import _pose_demo_keyframe  # noqa: E402

PAIRS = {0: "base", 1: "peg"}  # sync: the left hand (robot 0) holds the base, the right the peg


def main() -> None:
    env, _ = make(".bench/processed_sync", ["scene_file=.bench/train_sync_scene.pkl", *sys.argv[2:]])
    act = load_policy(env, sys.argv[1], sample=False)
    if os.environ.get("ZERO") == "1":
        act = lambda td: torch.zeros(1, env.nu)  # noqa: E731
    d = mujoco.MjData(env.sim.model)
    _pose_demo_keyframe(SimpleNamespace(info=env.sim.info, model=env.sim.model), d, env.prior,
                        int(env.prior.seg_end[0]))
    palms = [r.palm_body for r in env.sim.info.robots]
    demo_q = torch.tensor(np.stack([d.xquat[b] for b in palms]), dtype=torch.float32)
    td = env.reset()
    for step in range(1, 500):
        td["action"] = act(td)
        nxt = env.step(td)["next"]
        if step % 5 == 0:
            r = env.reader.read()
            parts = []
            for h, o in PAIRS.items():
                palm = 1e3 * float((r.palm[0, h] - r.com[o][0]).norm())
                tip = 1e3 * float(torch.cdist(r.tips[0, h], r.surface[o][0]).min())
                parts.append(f"{o}: palm-centre {palm:.0f} tip-surface {tip:.0f}")
            force = {k: round(float(v[0]), 1) for k, v in hand_forces(env).items()}
            q = env.sim.get("xquat")[0, palms].float()
            turn = torch.rad2deg(2 * torch.arccos((q * demo_q).sum(-1).abs().clamp(max=1))).round().tolist()
            print(f"t={step * env.dt:.2f} seg={int(env.seg[0])}", "; ".join(parts), "N", force, "palm turn deg", turn)
        if bool(nxt["done"][0]):
            print("done", round(step * env.dt, 2), "segment", int(env.seg[0]))
            break
        td = nxt.clone()


if __name__ == "__main__":
    main()
