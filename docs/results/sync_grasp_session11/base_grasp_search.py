"""Random search over constant left-hand (and wrist) residuals in sync's lift segment: can anything inside
the 0.25-rad clip make the prior's left hand lift the base?

    SCENE=.bench/train_sync_scene.pkl python docs/results/sync_grasp_session11/base_grasp_search.py \
        <processed> N SEED out.json [overrides]

The training environment (segments, curricula, pre-grasp), world 0, CPU MuJoCo, no reset noise. From the
lift segment on, the right hand squeezes +0.25 rad on every flexion joint (which lifts the peg, README)
and the left hand gets one sampled residual, held to the end: per finger (index, middle, ring, thumb) an
offset on its three flexion joints in [-0.1, 0.25], the thumb's rotation (joint 12) and each finger's
spread joint (0, 4, 8) in [-0.25, 0.25], the two Panda wrist joints (6, 7) in [-0.15, 0.15], and a dwell
(the arms held at the lift's first frame while the fingers close) of 0, 0.3 or 0.6 s. Score: the base's
largest lift (its lowest keypoint above its start) before the episode ends or the lift segment is left,
and whether the lift sub-goal was met (segment 2 reached).
"""
import json
import os
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).parent))
from lift_trace import dwell, make  # noqa: E402

FINGERS = {"index": (1, 2, 3), "middle": (5, 6, 7), "ring": (9, 10, 11), "thumb": (13, 14, 15)}
SPREAD = (0, 4, 8, 12)


def sample(rng) -> dict:
    return {"flex": {f: float(rng.uniform(-0.1, 0.25)) for f in FINGERS},
            "spread": {j: float(rng.uniform(-0.25, 0.25)) for j in SPREAD},
            "wrist": [float(rng.uniform(-0.15, 0.15)) for _ in range(2)],
            "dwell_s": float(rng.choice([0.0, 0.3, 0.6]))}


def residual(env, p: dict) -> torch.Tensor:
    names = env.sim.info.actuator_joint_names()
    idx = {n: i for i, n in enumerate(names)}
    a = torch.zeros(env.nu)
    for f, joints in FINGERS.items():
        for j in joints:
            a[idx[f"left/joint_{j}.0"]] = p["flex"][f]
            a[idx[f"right/joint_{j}.0"]] = 0.25
    for j, v in p["spread"].items():
        a[idx[f"left/joint_{j}.0"]] = v
    a[idx["left/panda_joint6"]], a[idx["left/panda_joint7"]] = p["wrist"]
    return a


def run(processed: str, overrides: list[str], p: dict) -> dict:
    env, _ = make(processed, overrides)
    if p["dwell_s"] > 0:
        dwell(env, p["dwell_s"])
    a = residual(env, p)
    td = env.reset()
    z0 = float(env.reader.read().kp["base"][0, :, 2].min())
    best, reached = 0.0, False
    for _ in range(600):
        td["action"] = (a if int(env.seg[0]) >= 1 else torch.zeros(env.nu)).expand(env.n, -1).clone()
        nxt = env.step(td)["next"]
        seg = int(env.seg[0])
        dz = float(env.reader.read().kp["base"][0, :, 2].min()) - z0
        if seg == 1 and abs(dz) < 1.0:  # (a simulation that blew up reads metres)
            best = max(best, dz)
        reached |= seg >= 2
        if bool(nxt["done"][0]) or seg >= 2:
            break
        td = nxt.clone()
    return {"base_lift_mm": round(1e3 * best, 1), "lift_met": reached}


def main(run=run, rank=lambda r: -r["base_lift_mm"]) -> None:
    """The search: ``run`` scores one sample, ``rank`` orders the best five (session 12's hold search passes its own)."""
    processed, n, seed, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    overrides = sys.argv[5:]
    rng = np.random.default_rng(seed)
    results = []
    for i in range(n):
        p = sample(rng)
        r = run(processed, overrides, p)
        results.append({**p, **r})
        print(i, r, flush=True)
        Path(out + ".tmp").write_text(json.dumps(results, indent=1))
        os.replace(out + ".tmp", out)  # a search cut short keeps its samples
    best = sorted(results, key=rank)[:5]
    print("best:", json.dumps(best, indent=1))


if __name__ == "__main__":
    main()
