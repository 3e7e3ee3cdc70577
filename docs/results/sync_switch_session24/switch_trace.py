"""Around sync's reach -> lift switch, a checkpoint's mean policy (zero-noise env, world 0). Per control step
from 0.1 s before the switch: the change of the right arm's a_demo, of its clipped residual and of its executed
target (norms over the Panda's 7 joints, rad) and the residual's size; after the switch also the right palm and
the peg's centre (world, mm), how far the right arm and hand are from their targets (rad) and the arm's joint
speed (rad/s). A palm that rises 10+ cm while the peg stays is the lift's old reach target pulling it (af9c074).
SEG: the switch into that segment instead (default 1, the lift; 4 is the insert, session 34: the peg's axis from the
vertical, deg, is printed too); PROCESSED: the processed demo (default .bench/processed_sync, the old alignment).

    [SEG=1] [PROCESSED=.bench/processed_sync] python docs/results/sync_switch_session24/switch_trace.py <checkpoint.pt> \
        [overrides, e.g. env.switch_blend_s=0.5]
"""
import math
import os
import sys
from pathlib import Path

import torch

R = Path(__file__).resolve().parent.parent
for sub in ("sync_lift_session15", "sync_grasp_session11"):
    sys.path.insert(0, str(R / sub))
from lift_trace import make  # noqa: E402
from policy_io import load_policy  # noqa: E402

BEFORE, AFTER = 5, 12  # control steps shown before and after the switch


def main() -> None:
    seg = int(os.environ.get("SEG", "1"))
    env, _ = make(os.environ.get("PROCESSED", ".bench/processed_sync"),
                  ["scene_file=.bench/train_sync_scene.pkl", *sys.argv[2:]])
    act = load_policy(env, sys.argv[1], sample=False)
    right = env.sim.info.robots[1]
    arm = torch.as_tensor(right.actuator_ids[:right.n_arm])
    hand = torch.as_tensor(right.actuator_ids[right.n_arm:])
    clip = env.cfg.residual_clip
    mm = lambda v: [round(1e3 * x) for x in v.tolist()]  # noqa: E731
    td, lines, prev, switch = env.reset(), [], None, None
    for step in range(1, 500):
        td["action"] = act(td)
        a_demo, res = env.demo_action()[0], td["action"][0].clamp(-clip, clip)
        target = env.targets(td["action"])[0]
        nxt = env.step(td)["next"]
        r = env.reader.read()
        line = (f"segment {int(env.seg[0])}: change of a_demo {(a_demo - prev[0])[arm].norm():.2f}, of the residual "
                f"{(res - prev[1])[arm].norm():.2f}, |residual| {res[arm].norm():.2f}" if prev is not None else "")
        if switch is not None or int(env.seg[0]) == seg:
            switch = switch or step
            line += (f"; right palm {mm(r.palm[0, 1])}, peg {mm(r.com['peg'][0])}; q - target: arm "
                     f"{float((r.q[0, arm] - target[arm]).norm()):.2f}, hand {float((r.q[0, hand] - target[hand]).norm()):.2f}; "
                     f"arm speed {float(r.qd[0, arm].norm()):.1f}; peg axis {_tilt_deg(r.kp['peg'][0]):.1f} deg")
        lines.append((step, line))
        prev = (a_demo, res)
        if (switch is not None and step - switch >= AFTER) or bool(nxt["done"][0]):
            break
        td = nxt.clone()
    if switch is None:
        print(f"segment {seg} was not reached")
        return
    for step, line in lines[max(0, switch - 1 - BEFORE):]:
        print(f"{(step - switch) * env.dt:+.2f} s {line}")


def _tilt_deg(kp) -> float:
    """The angle of the peg's axis (its first to last keypoint) from the vertical, deg."""
    axis = (kp[-1] - kp[0]).double()
    return math.degrees(math.acos(min(1.0, abs(float(axis[2])) / float(axis.norm()))))


if __name__ == "__main__":
    main()
