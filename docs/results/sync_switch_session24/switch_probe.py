"""Across sync's reach -> lift switch, a checkpoint's mean policy (zero-noise env, world 0): per control step
the change of the right arm's a_demo, of its clipped residual and of the executed target (norms over the
Panda's 7 joints, rad), and the residual's size.

    python docs/results/sync_switch_session24/switch_probe.py <checkpoint.pt> [overrides, e.g. env.switch_blend_s=0.5]
"""
import sys
from pathlib import Path

import torch

R = Path(__file__).resolve().parent.parent
for sub in ("sync_lift_session15", "sync_grasp_session11"):
    sys.path.insert(0, str(R / sub))
from lift_trace import make  # noqa: E402
from policy_io import load_policy  # noqa: E402


def main() -> None:
    env, _ = make(".bench/processed_sync", ["scene_file=.bench/train_sync_scene.pkl", *sys.argv[2:]])
    act = load_policy(env, sys.argv[1], sample=False)
    right = env.sim.info.robots[1]
    arm = torch.as_tensor(right.actuator_ids[:right.n_arm])
    clip = env.cfg.residual_clip
    td, prev = env.reset(), None
    for step in range(1, 60):
        td["action"] = act(td)
        a_demo, res = env.demo_action()[0, arm], td["action"][0, arm].clamp(-clip, clip)
        seg = int(env.seg[0])
        nxt = env.step(td)["next"]
        if prev is not None and 20 <= step <= 35:
            print(f"step {step} segment {seg}: change of a_demo {(a_demo - prev[0]).norm():.3f}, of the residual "
                  f"{(res - prev[1]).norm():.3f}, of the target {(a_demo + res - prev[0] - prev[1]).norm():.3f}; "
                  f"|residual| {res.norm():.3f}")
        prev = (a_demo, res)
        td = nxt.clone()


if __name__ == "__main__":
    main()
