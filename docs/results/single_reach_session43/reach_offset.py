"""Which of single_one_step's reaches fail, by how far eval's reset noise moved the peg: W randomized worlds of CPU
MuJoCo, the checkpoint's mean at its trained thresholds; for each world's first episode, the peg's start offset from
the scene's initial pose (x, y in mm, yaw in deg), whether the reach was met (delta_reach and delta_reach_rot), the
closest the palm came to the reach target (mm) with the rotation error then (deg), the smallest rotation error over
the reach (deg), and how the episode ended if not met (on the reach's timeout, or early: knocked over).

    [W=64] python docs/results/single_reach_session43/reach_offset.py <checkpoint.pt> [overrides]
"""
import math
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sync_lift_session15"))
from policy_io import first_episodes, first_subgoals, load_policy, sync_env  # noqa: E402


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n = int(os.environ.get("W", "64"))
    env = sync_env(n, overrides, ".bench/processed_single_one_step_smooth", noise=True, task="single_one_step")
    act = load_policy(env, ck)
    _, peg = env.subgoals.pairs[0]
    o = env.sim.info.object(peg)
    init = np.asarray(o.init_pos, float)[:2]
    start = None  # [N, 3] the peg's start offset: x, y (mm), yaw (deg)
    best = np.full((n, 3), np.inf)  # closest palm distance (mm), the rotation error then (deg), smallest rotation error
    ended = np.zeros(n, dtype=bool)  # the first episode ended while in the reach
    early = np.zeros(n, dtype=bool)  # ... before the reach's timeout
    for seg, seg_t, nxt, running in first_episodes(env, act):
        rd = env.reader.read()
        if start is None:  # the peg after the first control step: it stands where the reset put it (untouched)
            start = _offsets(rd.pos[peg].numpy(), rd.quat[peg].numpy(), o, init)
        pq = env.subgoals.quantities(rd, seg)  # the segment the step began in (a met reach has moved env.seg on)
        d, rot = 1e3 * pq.d_h2o[:, 0].numpy(), np.degrees(pq.rot_h2o[:, 0].numpy())
        here = running.numpy() & (seg.numpy() == 0)
        closer = here & (d < best[:, 0])
        best[closer, 0], best[closer, 1] = d[closer], rot[closer]
        best[here, 2] = np.minimum(best[here, 2], rot[here])
        done = nxt["done"].reshape(-1).numpy() & here
        ended |= done
        early |= done & (seg_t.numpy() + 2 * env.dt < float(env.seg_timeout[0]))
    reached = first_subgoals(env)
    met = reached >= 1
    print(f"{ck}: {n} worlds of single_one_step, the mean, eval's reset noise" + "".join(f"; {s}" for s in overrides))
    print(f"  thresholds {env.thresholds()}; the reach met in {int(met.sum())} of {n}; not met: "
          f"{int((~met & ended & ~early).sum())} on the reach's timeout, {int((~met & early).sum())} early")
    print("  world | peg's start offset x, y (mm), yaw (deg) | |xy| (mm) | met | closest palm (mm) | rot then (deg) | "
          "smallest rot (deg) | end")
    r = np.linalg.norm(start[:, :2], axis=1)
    for w in np.argsort(r):
        end = "met" if met[w] else ("early" if early[w] else "timeout")
        print(f"  {w:3d} | {start[w, 0]:+6.1f} {start[w, 1]:+6.1f} {start[w, 2]:+5.1f} | {r[w]:5.1f} | {int(met[w])} | "
              f"{best[w, 0]:6.1f} | {best[w, 1]:5.1f} | {best[w, 2]:5.1f} | {end}")
    for lo, hi in ((0, 40), (40, 70), (70, 100), (100, 150)):
        sel = (r >= lo) & (r < hi)
        if sel.any():
            print(f"  |xy| {lo}-{hi} mm: met {int(met[sel].sum())} of {int(sel.sum())}; median closest palm "
                  f"{np.median(best[sel, 0]):.1f} mm, rot then {np.median(best[sel, 1]):.1f} deg")


def _offsets(pos: np.ndarray, quat: np.ndarray, o, init: np.ndarray) -> np.ndarray:
    """[N, 3] the peg's pose as offsets from the scene's initial pose: x, y (mm), yaw (deg; the reset turns about z)."""
    yaw = np.degrees(2 * np.arctan2(quat[:, 3], quat[:, 0]))
    base_yaw = math.degrees(2 * math.atan2(float(o.init_quat[3]), float(o.init_quat[0])))
    return np.concatenate([1e3 * (pos[:, :2] - init), ((yaw - base_yaw + 180) % 360 - 180)[:, None]], 1)


if __name__ == "__main__":
    main()
