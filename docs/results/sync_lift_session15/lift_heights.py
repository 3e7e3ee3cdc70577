"""How high a checkpoint's policy lifts each object in the sync lift segment: zero initial-pose noise, the
checkpoint's curricula, W worlds of CPU MuJoCo, actions sampled as in training (or the mean: MEAN=1).
Prints, per object, the highest its lowest keypoint got above the table during the lift segment (mm) over
the worlds that reached it, and how many completed the segment.

    [W=16] [MEAN=1] python docs/results/sync_lift_session15/lift_heights.py <checkpoint.pt> [overrides]
"""
import os
import sys

import torch
from policy_io import load_policy, zero_noise_env

LIFT = 1  # the sync task's segment index of "lift"


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n, mean = int(os.environ.get("W", "16")), os.environ.get("MEAN") == "1"
    env = zero_noise_env(n, overrides)
    act = load_policy(env, ck, sample=not mean)
    torch.manual_seed(0)
    objs = env.reader.objects
    td = env.reset()
    z0 = torch.stack([env.reader.read().kp[o][..., 2].amin(-1) for o in objs], 1)
    best = torch.full((n, len(objs)), -1.0)
    seen, done_lift, alive = torch.zeros(n, dtype=torch.bool), torch.zeros(n, dtype=torch.bool), torch.ones(n, dtype=torch.bool)
    for _ in range(int(env.prior.duration / env.dt * 3)):
        td["action"] = act(td)
        nxt = env.step(td)["next"]
        z = torch.stack([env.reader.read().kp[o][..., 2].amin(-1) for o in objs], 1) - z0
        in_lift = alive & (env.seg == LIFT)
        seen |= in_lift
        done_lift |= alive & (env.seg > LIFT)
        best = torch.where(in_lift.unsqueeze(1), torch.maximum(best, z), best)
        alive &= ~nxt["done"].reshape(-1)
        if not alive.any():
            break
        td = nxt.clone()
    print(f"{ck}: {int(seen.sum())} of {n} worlds reached the lift, {int(done_lift.sum())} completed it")
    for j, o in enumerate(objs):
        b = 1e3 * best[seen, j]
        if len(b):
            print(f"  {o}: highest lift mm  median {float(b.median()):.0f}  max {float(b.max()):.0f}  "
                  f"worlds above 50 mm {int((b > 50).sum())}")


if __name__ == "__main__":
    main()
