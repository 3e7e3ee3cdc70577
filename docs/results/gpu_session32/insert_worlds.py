"""insert.py over W worlds from randomized initial object poses (eval's reset: the scene's poses plus
reset.pos_noise / rot_noise), the checkpoint's mean action, the goal threshold at DELTA_GOAL (default 0.01 m).
Each world runs one episode. For the worlds whose pre-insert completes, the peg in the base's frame at that step
(lateral offset from the hole's axis, height of its lower end above the hole's top face, tilt; insert.py's
measures), and in the insert the closest the peg's lower end came to the axis while at or below 2 mm above the top
face (nan: it never got that low), and the mean of the ``goal_relative`` term's value (std STD, default 0.01 m as configured; unscaled) over
its insert steps, on the full relative distance, on the lateral one (``lateral: true``) and on the lateral one of
the peg's lower end (``keypoints: [0]``, the config's): what
each would pay the world's trajectory, and over the insert's steps with the peg's end 0-2 cm above the top face
(the approach); and the tilt and time at that closest step and the deepest the peg's end got into the hole (below the
top face within HOLE_R, default 13 mm, of the axis) in the insert. Prints each world and the medians.

    [W=16] [STD=0.01] [DELTA_GOAL=0.01] [PROCESSED=.bench/processed_sync_smooth] [HOLE_TOP=0.05] [HOLE_R=0.013] \
        python docs/results/gpu_session32/insert_worlds.py <checkpoint.pt> [overrides]
"""
import math
import os
import sys
from pathlib import Path

import numpy as np
import torch

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "sync_lift_session15"))
sys.path.insert(0, str(HERE))
from insert import INSERT, PRE_INSERT, peg_in_hole  # noqa: E402
from policy_io import first_episodes, first_subgoals, load_ppo, set_delta_goal, sync_env  # noqa: E402

from demobot.envs.rewards import pair_context  # noqa: E402
from demobot.rewards.terms import GoalRelative  # noqa: E402


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n = int(os.environ.get("W", "16"))
    delta, hole_top = float(os.environ.get("DELTA_GOAL", "0.01")), float(os.environ.get("HOLE_TOP", "0.05"))
    env = sync_env(n, overrides, os.environ.get("PROCESSED", ".bench/processed_sync_smooth"), noise=True)
    ppo = load_ppo(env, ck)
    set_delta_goal(env, delta)
    base_local = np.asarray(env.sim.info.object("base").keypoints_local)
    noise = {"pos_noise": env.c.reset.pos_noise, "rot_noise": env.c.reset.rot_noise}
    print(f"{ck}: {n} worlds from randomized poses ({noise}), the mean, delta_goal {1e3 * delta:.1f} mm, "
          f"{' '.join(overrides)}")
    std = float(os.environ.get("STD", "0.01"))  # goal_relative's std (conf/reward_term/goal_relative.yaml)
    # the full relative distance, the lateral one over all keypoints, and the lateral one of the peg's lower end
    asm = env.assembly_frame
    peg_robot = next(r for r, o in env.subgoals.pairs if o == "peg")  # goal_relative reads only the peg's pair
    terms = (GoalRelative(std=std), GoalRelative(std=std, lateral=True), GoalRelative(std=std, lateral=True, keypoints=[0]))
    rel_sum, rel_n = np.zeros((n, 3)), np.zeros(n)  # [world, (full, lateral, lateral of the end)]
    near_sum, near_n = np.zeros(3), 0  # the same over the steps with the peg's end within 2 cm above the top face
    at_pre = [None] * n  # (lateral, height above the top face, tilt) as the pre-insert completes
    closest = np.full(n, np.nan)  # the insert's closest lateral offset with the peg's end at the top face
    tilt_there = np.full(n, np.nan)  # the peg's tilt at that step (session 34: aligned pegs that do not go in)
    t_there = np.full(n, np.nan)  # and the time into the insert segment at that step (s)
    deepest = np.full(n, np.nan)  # the deepest the peg's end got into the hole in the insert (mm)
    hole_r = 1e3 * float(os.environ.get("HOLE_R", "0.013"))  # the default base's: peg radius 12 mm + 1 mm clearance
    for seg, seg_t, _, running in first_episodes(env, lambda td: ppo.act_inference(td["observation"])):
        rd = env.reader.read()
        ids = asm[2]
        ctx = pair_context(rd, peg_robot, "peg", env.prior.goals["peg"][seg], torch.zeros(n), env.prior.seg_stage[seg], {},
                           {}, partner_frame=rd.kp["base"][:, ids], partner_goal_frame=env.prior.goals["base"][seg][:, ids])
        r_rel = np.stack([t.value(ctx).cpu().numpy() for t in terms], 1)  # [N, 3]
        for w in range(n):
            if not running[w]:
                continue
            s = int(seg[w])
            if s not in (PRE_INSERT, INSERT):
                continue
            lat, dep, tilt = peg_in_hole(base_local, rd.kp["base"][w].cpu().numpy(), rd.kp["peg"][w].cpu().numpy(),
                                         hole_top)
            if s == PRE_INSERT and int(env.seg[w]) == INSERT:
                at_pre[w] = (lat, -dep, tilt)
            if s == INSERT:
                rel_sum[w], rel_n[w] = rel_sum[w] + r_rel[w], rel_n[w] + 1
                if -20.0 <= dep <= 0.0:
                    near_sum, near_n = near_sum + r_rel[w], near_n + 1
            if s == INSERT and lat < hole_r:  # over the hole's footprint (beside the base, "depth" is the table's)
                deepest[w] = dep if np.isnan(deepest[w]) else max(deepest[w], dep)
            if s == INSERT and dep >= -2.0 and not lat >= closest[w]:  # (a nan closest: the first such step)
                closest[w], tilt_there[w], t_there[w] = lat, tilt, float(seg_t[w])
    reached = first_subgoals(env)
    print("  world | sub-goals | at the pre-insert's end: lateral (mm), height above the top (mm), "
          "tilt (deg) | the insert's closest lateral at the top face (mm) | goal_relative over the insert: full, lateral, "
          "lateral of the end | at that closest step: the tilt (deg) and the time into the insert (s); the deepest the "
          "end got into the hole (mm)")
    for w in range(n):
        pre = "-" if at_pre[w] is None else f"{at_pre[w][0]:5.1f}, {at_pre[w][1]:5.1f}, {at_pre[w][2]:5.1f}"
        mean = rel_sum[w] / rel_n[w] if rel_n[w] else np.full(3, math.nan)
        print(f"  {w:3d} | {reached[w]} | {pre} | {closest[w]:5.1f} | " + ", ".join(f"{v:.3f}" for v in mean)
              + f" | {tilt_there[w]:5.1f}, {t_there[w]:4.2f}, {deepest[w]:6.1f}")
    done_pre = [p for p in at_pre if p is not None]
    if done_pre:
        med = np.median(np.array(done_pre), axis=0)
        print(f"  {len(done_pre)} of {n} completed the pre-insert; median at its end: lateral {med[0]:.1f} mm, "
              f"height {med[1]:.1f} mm, tilt {med[2]:.1f} deg; the insert's closest lateral at the top face, "
              f"median {np.nanmedian(closest) if np.isfinite(closest).any() else math.nan:.1f} mm "
              f"({int(np.isfinite(closest).sum())} got that low); the insert completed in "
              f"{int((reached > INSERT).sum())}; goal_relative over the insert's steps, mean: full "
              f"{rel_sum[:, 0].sum() / max(1, rel_n.sum()):.3f}, lateral {rel_sum[:, 1].sum() / max(1, rel_n.sum()):.3f}, "
              f"lateral of the end {rel_sum[:, 2].sum() / max(1, rel_n.sum()):.3f}; over the {near_n} steps with the "
              f"peg's end 0-2 cm above the top face: full {near_sum[0] / max(1, near_n):.3f}, lateral "
              f"{near_sum[1] / max(1, near_n):.3f}, lateral of the end {near_sum[2] / max(1, near_n):.3f}")
    aligned = closest < 1.0
    if aligned.any():
        print(f"  the {int(aligned.sum())} whose end came under 1 mm of the axis at the top face: tilt there, median "
              f"{np.median(tilt_there[aligned]):.1f} deg (quartiles {np.percentile(tilt_there[aligned], 25):.1f}, "
              f"{np.percentile(tilt_there[aligned], 75):.1f}), {np.median(t_there[aligned]):.2f} s into the insert; "
              f"the deepest their end got, median "
              f"{np.nanmedian(deepest[aligned]):.1f} mm (the insert's goal: ~39 mm)")


if __name__ == "__main__":
    main()
