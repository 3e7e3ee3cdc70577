"""Where sync's insert stops: the peg in the base's frame through the pre-insert and the insert. One world from the
demo's object poses, the checkpoint's mean action, the goal threshold at DELTA_GOAL (default 0.01 m, where
9,182 completes the align and the pre-insert and never the insert). Every STRIDE control steps of those two
segments, and once for the demo's goal of each:
  - d base / d peg: each object's distance to the segment's goal (mean keypoint distance, what delta_goal is
    compared with), mm;
  - lateral: how far the peg's lower end is off the hole's axis, mm (the hole's radius is 1 mm larger than the
    peg's: more than 1 mm off with the end below the top face is a peg against the wall);
  - depth: how far the peg's lower end is below the hole's top face, mm (negative: above it; the hole is 40 deep);
  - tilt: the angle between the peg's axis and the hole's, degrees;
  - contacts: the normal force (N) on the peg from the base and from its hand.
The base's pose comes from its keypoints (Kabsch on the corners of its bounding box), the peg's axis from its
three axis keypoints, so the demo's goals (keypoints only) are read the same way as the simulation.

    [STRIDE=10] [DELTA_GOAL=0.01] [PROCESSED=.bench/processed_sync_smooth] [HOLE_TOP=0.05] \
        python docs/results/gpu_session32/insert.py <checkpoint.pt> [overrides]
"""
import math
import os
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "sync_lift_session15"))
sys.path.insert(0, str(HERE.parent / "sync_drift_session31"))
from drift import contact_forces, touching  # noqa: E402
from policy_io import load_ppo, set_delta_goal, zero_noise_env  # noqa: E402

PRE_INSERT, INSERT = 3, 4  # sync: reach, lift, align, pre_insert, insert


def frame_from_keypoints(local: np.ndarray, world: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R, t) with world ~= local @ R.T + t (Kabsch, no scaling)."""
    lc, wc = local.mean(0), world.mean(0)
    u, _, vt = np.linalg.svd((local - lc).T @ (world - wc))
    d = np.sign(np.linalg.det(vt.T @ u.T))
    r = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return r, wc - r @ lc


def peg_in_hole(base_local, base_kp, peg_kp, hole_top: float) -> tuple[float, float, float]:
    """(lateral mm, depth mm, tilt deg) of the peg's lower end and axis in the base's frame."""
    r, t = frame_from_keypoints(base_local, base_kp)
    ends = (peg_kp[[0, -1]] - t) @ r  # the peg's two axis ends in the base's frame
    low, high = ends[np.argmin(ends[:, 2])], ends[np.argmax(ends[:, 2])]
    axis = (high - low) / np.linalg.norm(high - low)
    tilt = math.degrees(math.acos(min(1.0, abs(float(axis[2])))))
    return 1e3 * float(np.linalg.norm(low[:2])), 1e3 * (hole_top - float(low[2])), tilt


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    stride = int(os.environ.get("STRIDE", "10"))
    delta, hole_top = float(os.environ.get("DELTA_GOAL", "0.01")), float(os.environ.get("HOLE_TOP", "0.05"))
    env = zero_noise_env(1, overrides, os.environ.get("PROCESSED", ".bench/processed_sync_smooth"))
    ppo = load_ppo(env, ck)
    set_delta_goal(env, delta)
    info, goals = env.sim.info, env.subgoals.prior.goals
    base_local = np.asarray(info.object("base").keypoints_local)
    print(f"{ck}: one world, the mean, delta_goal {1e3 * delta:.1f} mm, {' '.join(overrides)}")
    for seg in (PRE_INSERT, INSERT):
        lat, dep, tilt = peg_in_hole(base_local, goals["base"][seg].cpu().numpy(), goals["peg"][seg].cpu().numpy(),
                                     hole_top)
        print(f"  the demo's {['pre_insert', 'insert'][seg - PRE_INSERT]} goal: lateral {lat:.1f} mm, depth {dep:.1f} mm, "
              f"tilt {tilt:.1f} deg")
    print("  segment | t (s) | d base / d peg (mm) | lateral (mm) | depth (mm) | tilt (deg) | contacts on the peg (N)")
    td, k, t_seg, last = env.reset(), 0, 0, None
    for _ in range(int(env.prior.duration / env.dt * 4)):
        td["action"] = ppo.act_inference(td["observation"])
        seg = int(env.seg[0])
        nxt = env.step(td)["next"]
        done = bool(nxt["done"][0])
        if seg != last:
            last, t_seg = seg, 0
        t_seg += 1
        if seg >= PRE_INSERT and (t_seg % stride == 0 or done or int(env.seg[0]) != seg):
            rd = env.reader.read()
            kp = {o: rd.kp[o][0].cpu().numpy() for o in ("base", "peg")}
            d = {o: 1e3 * float(np.linalg.norm(kp[o] - goals[o][seg].cpu().numpy(), axis=-1).mean()) for o in kp}
            lat, dep, tilt = peg_in_hole(base_local, kp["base"], kp["peg"], hole_top)
            touch = touching(contact_forces(env)["peg"])
            name = ["pre_insert", "insert"][seg - PRE_INSERT]
            print(f"  {name} | {t_seg * env.dt:4.2f} | {d['base']:5.1f} / {d['peg']:5.1f} | {lat:5.1f} | {dep:6.1f} | "
                  f"{tilt:5.1f} | {touch}")
        k += 1
        if done:
            print(f"  the episode ended in segment {seg} after {k * env.dt:.2f} s")
            return
        td = nxt.clone()


if __name__ == "__main__":
    main()
