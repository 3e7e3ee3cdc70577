"""Where the left hand's palm and fingertips (index, middle, ring, thumb) are in the base's frame (mm) in the
lift segment, zero-noise sync env, world 0: the prior (no checkpoint) or a checkpoint's mean policy
(SAMPLE=1: sampled). The base's post spans x +-15, y 110-140 mm; its block x, y +-40, z 0-50 mm.

    [SAMPLE=1] python docs/results/sync_lift_session15/fingertips_in_base_frame.py [<checkpoint.pt>]
"""
import os
import sys
from pathlib import Path

import torch

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "sync_grasp_session11"))
from lift_trace import make  # noqa: E402
from policy_io import load_policy  # noqa: E402

from demobot.utils.rotations import quat_apply  # noqa: E402


def main() -> None:
    env, _ = make(".bench/processed_sync", ["scene_file=.bench/train_sync_scene.pkl"])
    act = (load_policy(env, sys.argv[1], sample=os.environ.get("SAMPLE") == "1") if len(sys.argv) > 1
           else (lambda td: torch.zeros(1, env.nu)))
    left = [r.name for r in env.sim.info.robots].index("left")
    torch.manual_seed(1)
    td, prev = env.reset(), 0
    for step in range(1, 600):
        td["action"] = act(td)
        nxt = env.step(td)["next"]
        seg, rd = int(env.seg[0]), env.reader.read()
        if seg == 1 and (prev == 0 or step % 10 == 0):
            p, q = rd.pos["base"][0], rd.quat["base"][0]
            q_inv = q * torch.tensor([1.0, -1.0, -1.0, -1.0])

            def rel(x):
                return [round(float(v)) for v in (1e3 * quat_apply(q_inv.expand(len(x), 4), x - p)).reshape(-1)]

            print(f"t={step * env.dt:.2f} palm {rel(rd.palm[0, left][None])} tips "
                  + " ".join(str(rel(t[None])) for t in rd.tips[0, left]))
        prev = seg
        if bool(nxt["done"][0]):
            print("done", round(step * env.dt, 2), "segment", seg)
            break
        td = nxt.clone()


if __name__ == "__main__":
    main()
