"""The first 0.24 s after sync's reach -> lift switch, a checkpoint's mean policy (zero-noise env, world 0): the
right palm and the peg's centre (world, mm), how far the right arm and hand are from their joint targets
(norms, rad) and the arm's joint speed (rad/s). A palm that rises 10+ cm while the peg stays is the lift's
reach target pulling it (fixed in af9c074).

    python docs/results/sync_switch_session24/switch_trace.py <checkpoint.pt> [overrides]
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
    hand = torch.as_tensor(right.actuator_ids[right.n_arm:])
    td, switch = env.reset(), None
    for step in range(1, 500):
        td["action"] = act(td)
        target = env.targets(td["action"])
        nxt = env.step(td)["next"]
        if switch is None and int(env.seg[0]) == 1:
            switch = step
        if switch is not None:
            r = env.reader.read()
            mm = lambda v: [round(1e3 * x) for x in v.tolist()]  # noqa: E731
            print(f"+{(step - switch) * env.dt:.2f} s: right palm {mm(r.palm[0, 1])}, peg {mm(r.com['peg'][0])}; "
                  f"q - target: arm {float((r.q[0, arm] - target[0, arm]).norm()):.2f}, hand "
                  f"{float((r.q[0, hand] - target[0, hand]).norm()):.2f}; arm speed {float(r.qd[0, arm].norm()):.1f}")
            if step - switch >= 12:
                break
        if bool(nxt["done"][0]):
            print("done before the switch" if switch is None else "done")
            break
        td = nxt.clone()


if __name__ == "__main__":
    main()
