"""What the right arm does as async's handle reach begins: W randomized worlds of CPU MuJoCo (eval's reset
noise), the checkpoint's mean action and thresholds. For each world, over the first 1.5 s of segment SEG (5,
reach_handle): the right arm's largest applied residual (rad, after the clip and env.waiting_robot_residual's
zeroing), its palm's speed (m/s) and its palm's distance to the reach target (mm); medians over the worlds in
0.1-s bins, and when each world's right hand first touched the handle (TOUCH_N newtons).

    [W=32] [SEG=5] python docs/results/gpu_session40/async_cpu/switch_residual.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import numpy as np
import torch

for sub in ("sync_lift_session15", "sync_drift_session31"):
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / sub))
from drift import contact_forces  # noqa: E402
from policy_io import first_episodes, load_policy, sync_env  # noqa: E402

TOUCH_N = float(os.environ.get("TOUCH_N", "0.01"))


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n, seg_to = int(os.environ.get("W", "32")), int(os.environ.get("SEG", "5"))
    env = sync_env(n, overrides, ".bench/processed_async", noise=True, task="async")
    act = load_policy(env, ck)
    right = next(i for i, r in enumerate(env.sim.info.robots) if r.name == "right")
    rob = env.sim.info.robots[right]
    arm = torch.as_tensor(rob.actuator_ids[:rob.n_arm])
    p = next(i for i, (r, _) in enumerate(env.subgoals.pairs) if r == right)
    bins = 15
    res, speed, dist = (np.full((n, bins), np.nan) for _ in range(3))
    touch = np.full(n, np.nan)
    prev = None
    for seg, seg_t, nxt, running in first_episodes(env, lambda td: _store(act, td, env)):
        rd = env.reader.read()
        palm = rd.palm[:, right].cpu().numpy()
        here = ((seg == seg_to) & running).numpy()
        if prev is not None:
            v = np.linalg.norm(palm - prev, axis=1) / env.dt
            b = np.minimum((seg_t.numpy() / 0.1).astype(int), bins)
            delta = _store.last.clamp(-env.cfg.residual_clip, env.cfg.residual_clip)
            if env.residual_keep is not None:
                delta = delta * env.residual_keep[seg]
            r = delta[:, arm].abs().amax(1).numpy()
            d = 1e3 * torch.linalg.norm(rd.palm[:, right] - env.subgoals.reach_targets(rd, seg)[:, p], dim=-1).numpy()
            for w in np.flatnonzero(here & (b < bins)):
                res[w, b[w]], speed[w, b[w]], dist[w, b[w]] = r[w], v[w], d[w]
                if np.isnan(touch[w]) and contact_forces(env, w)["handle"].get("right", 0.0) >= TOUCH_N:
                    touch[w] = float(seg_t[w])
        prev = palm
    print(f"{ck}: {n} worlds of async, the mean; segment {seg_to}'s first 1.5 s" + "".join(f"; {o}" for o in overrides))
    print("  s into it | right arm's largest residual (rad) | palm speed (m/s) | palm to the reach target (mm) | worlds")
    for b in range(bins):
        ok = ~np.isnan(res[:, b])
        if ok.any():
            print(f"  {0.1 * b:.1f}-{0.1 * (b + 1):.1f} | {np.median(res[ok, b]):.3f} | {np.median(speed[ok, b]):.2f} | "
                  f"{np.median(dist[ok, b]):.0f} | {int(ok.sum())}")
    t = touch[~np.isnan(touch)]
    print(f"  the right hand touched the handle in the first 1.5 s in {len(t)} of {n}: at "
          + (", ".join(f"{x:.2f}" for x in np.sort(t)) or "-") + " s")


def _store(act, td, env):
    _store.last = act(td).detach().cpu()
    return _store.last.to(env.device)


if __name__ == "__main__":
    main()
