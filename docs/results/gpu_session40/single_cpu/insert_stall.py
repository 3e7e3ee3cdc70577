"""Where the single-arm peg stops under the policy's mean (eval's way of acting) and under a draw (training's): W
randomized worlds of CPU MuJoCo (eval's reset noise), the checkpoint's thresholds; for each world that gets to the
insert segment, at its closest approach to the goal in it: the peg's offset from its goal pose (the mean over its
axis keypoints of keypoint - goal: across the hole's axis, and along it, + = above), its axis' tilt from the goal's
(deg) and the time into the segment (s); the medians per way of acting. The hole's radial clearance is 1 mm.

    [W=32] python docs/results/gpu_session40/single_cpu/insert_stall.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "sync_lift_session15"))
from policy_io import first_episodes, load_policy, sync_env  # noqa: E402


def run(ck: str, overrides: list, sample: bool, n: int) -> None:
    env = sync_env(n, overrides, ".bench/processed_single_one_step_smooth", noise=True, task="single_one_step")
    act = load_policy(env, ck, sample=sample)
    torch.manual_seed(0)
    last = env.prior.num_segments - 1
    best = np.full(n, np.inf)
    rec = np.full((n, 4), np.nan)  # across (mm), along (mm), tilt (deg), s into the segment
    for seg, seg_t, _nxt, running in first_episodes(env, act):
        here = ((seg == last) & running).numpy()
        if not here.any():
            continue
        kp = env.reader.read().kp["peg"]  # [N, K, 3] along the axis
        goal = env.prior.goals["peg"][last].unsqueeze(0)  # [1, K, 3]: the base is fixed
        d = 1e3 * torch.linalg.norm(kp - goal, dim=-1).mean(-1).cpu().numpy()  # mm
        off = (kp - goal).mean(1).cpu().numpy()  # [N, 3]
        a, g = kp[:, -1] - kp[:, 0], goal[:, -1] - goal[:, 0]
        cos = (a * g).sum(-1) / (a.norm(dim=-1) * g.norm(dim=-1)).clamp_min(1e-9)
        tilt = torch.rad2deg(torch.arccos(cos.clamp(-1, 1))).cpu().numpy()
        closer = here & (d < best)
        best = np.where(closer, d, best)
        rec[closer] = np.stack([1e3 * np.hypot(off[:, 0], off[:, 1]), 1e3 * off[:, 2], tilt,
                                seg_t.numpy()], 1)[closer]
    got = np.isfinite(best)
    med = np.nanmedian(rec[got], 0) if got.any() else [np.nan] * 4
    print(f"{'a draw' if sample else 'the mean'}: {int(got.sum())} in the insert; at the closest (median): "
          f"{np.median(best[got]):.1f} mm from the goal, {med[0]:.1f} mm across the axis, {med[1]:+.1f} mm along "
          f"it, tilted {med[2]:.1f} deg, {med[3]:.2f} s in")
    for w in np.flatnonzero(got):
        print(f"  {w:3d} | {best[w]:5.1f} mm | across {rec[w, 0]:5.1f} | along {rec[w, 1]:+6.1f} | tilt "
              f"{rec[w, 2]:4.1f} | {rec[w, 3]:.2f} s")


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n = int(os.environ.get("W", "32"))
    print(f"{ck}: {n} worlds of single_one_step, eval's reset noise" + "".join(f"; {o}" for o in overrides))
    for sample in (False, True):
        run(ck, overrides, sample, n)


if __name__ == "__main__":
    main()
