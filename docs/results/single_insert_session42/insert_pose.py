"""Where single_one_step's peg stops in the insert: W randomized worlds of CPU MuJoCo (eval's reset noise), the
checkpoint's mean (and, SAMPLE=1, a draw as in training) at its trained thresholds (DELTA_GOAL: the carry's and
the align's instead; the insert's at INSERT_GOAL, 2 mm, so its episodes go on to its timeout): where each world's first
episode stopped (the segment after its last sub-goal), and for each first
episode that reaches the insert, at the step of its closest approach to the insert's goal (d_goal, mm): the peg's
lower end's offset across the hole's axis and its upper end's (goal_relative's and goal_axis's quantities,
RewardContext.d_goal_in_partner, mm), the tilt they make over the peg's length (deg), and how far the lower end
still is from its goal along the axis (mm, the depth left), and what presses on the hole object then (N); and the same offsets at the insert's first step, where the
align left the peg.

    [W=32] [SAMPLE=0] [DELTA_GOAL=<m>] [INSERT_GOAL=0.002] [ZERO_ARM=1 [ARM_SCALE=0]] python docs/results/single_insert_session42/insert_pose.py <checkpoint.pt> [overrides]
"""
import math
import os
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sync_lift_session15"))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sync_drift_session31"))
from drift import contact_forces  # noqa: E402
from policy_io import arms_zeroed, first_episodes, first_subgoals, gated, load_policy, sync_env  # noqa: E402

from demobot.envs.rewards import pair_context  # noqa: E402
from demobot.utils.rotations import quat_apply  # noqa: E402


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n, sample = int(os.environ.get("W", "32")), os.environ.get("SAMPLE", "0") == "1"
    env = sync_env(n, overrides, ".bench/processed_single_one_step_smooth", noise=True, task="single_one_step")
    act = load_policy(env, ck, sample)
    if os.environ.get("DELTA_GOAL"):  # the carry's and the align's threshold instead of the checkpoint's (m)
        for cur in env.c.curricula.values():  # goal_threshold, not insert_threshold (a segments= one)
            if getattr(cur, "threshold", None) == "delta_goal" and not getattr(cur, "segments", None):
                cur.delta = float(os.environ["DELTA_GOAL"])
    # the insert's threshold (insert_threshold, or env.delta_goal's) set to eval's final 2 mm, so an episode goes on
    # to the insert's timeout instead of ending where the trained threshold (5 cm) is first met
    for cur in env.c.curricula.values():
        if getattr(cur, "threshold", None) == "delta_goal" and getattr(cur, "segments", None) == ["insert"]:
            cur.delta = float(os.environ.get("INSERT_GOAL", "0.002"))
    labels = [s.label for s in env.task.segments]
    ins = labels.index("insert")
    if os.environ.get("ZERO_ARM"):  # the arm's residual scaled by ARM_SCALE (0: the arm on the prior) in the insert
        keep = arms_zeroed(env, env.sim.info.robots, float(os.environ.get("ARM_SCALE", "0")))
        act = gated(act, env, lambda seg: seg == ins, keep)
    p = next(i for i, (_, o) in enumerate(env.subgoals.pairs) if o == env.assembly_frame[0])
    robot, peg = env.subgoals.pairs[p]
    _, hole, ids = env.assembly_frame
    length = float(np.linalg.norm(np.diff(env.sim.info.object(peg).keypoints_local[[0, -1]], axis=0)))
    best = np.full((n, 4), np.nan)  # d_goal, lateral lower end, lateral upper end, depth left (mm)
    touch = [""] * n  # what presses on the hole object at the closest approach (N)
    start = np.full((n, 4), np.nan)  # the same at the insert's first step (where the align left the peg)
    # the peg's axis in the palm's frame and the palm's orientation (world), at the insert's start: how far each has
    # turned by the closest approach (deg) says whether the peg turned in the grasp or the hand turned it
    axis0, palm0 = np.full((n, 3), np.nan), np.full((n, 4), np.nan)
    turned = np.full((n, 2), np.nan)
    for seg, _, nxt, running in first_episodes(env, act):
        rd = env.reader.read()
        th = env.thresholds()
        pq = env.subgoals.quantities(rd, env.seg)
        goal = pq.goals[peg]
        ctx = pair_context(rd, robot, peg, goal, pq.height[:, p], env.prior.seg_stage[env.seg], {}, th,
                           partner_frame=rd.kp[hole][:, ids], partner_goal_frame=rd.kp[hole][:, ids]
                           if env.subgoals.hole_goal is not None else env.prior.goals[hole][env.seg][:, ids])
        d = 1e3 * pq.d_goal[:, p].numpy()
        lat0 = 1e3 * ctx.d_goal_in_partner(lateral=True, keypoints=[0]).numpy()
        lat2 = 1e3 * ctx.d_goal_in_partner(lateral=True, keypoints=[len(rd.kp[peg][0]) - 1]).numpy()
        full0 = 1e3 * ctx.d_goal_in_partner(lateral=False, keypoints=[0]).numpy()
        depth = np.sqrt(np.clip(full0 ** 2 - lat0 ** 2, 0, None))
        here = running.numpy() & (env.seg.numpy() == ins)
        first = here & np.isnan(start[:, 0])
        start[first] = np.stack([d, lat0, lat2, depth], 1)[first]
        pq_ = rd.palm_quat[:, robot]
        ax = torch.nn.functional.normalize(rd.kp[peg][:, -1] - rd.kp[peg][:, 0], dim=-1)
        ax_palm = quat_apply(pq_ * torch.tensor([1.0, -1.0, -1.0, -1.0]), ax).numpy()  # by the conjugate (wxyz)  # the peg's axis in the palm's frame
        axis0[first], palm0[first] = ax_palm[first], pq_.numpy()[first]
        better = here & ~(d >= best[:, 0])
        best[better] = np.stack([d, lat0, lat2, depth], 1)[better]
        in_grasp = np.degrees(np.arccos(np.clip((ax_palm * axis0).sum(-1), -1, 1)))
        hand = np.degrees(2 * np.arccos(np.clip(np.abs((pq_.numpy() * palm0).sum(-1)), 0, 1)))
        turned[better] = np.stack([in_grasp, hand], 1)[better]
        for w in np.flatnonzero(better):
            touch[w] = " ".join(f"{g}:{f:.1f}" for g, f in sorted(contact_forces(env, int(w))[hole].items())
                                if g != "table" and f > 0.01) or "-"
    got = ~np.isnan(best[:, 0])
    reached = first_subgoals(env)
    stops = {labels[k] if k < len(labels) else "success": int((reached == k).sum()) for k in sorted(set(reached.tolist())) if k >= 0}
    tilt = np.degrees(np.arcsin(np.clip(np.abs(best[:, 2] - best[:, 1]) / (1e3 * length), 0, 1)))
    print(f"{ck}: {n} worlds of single_one_step, {'a draw' if sample else 'the mean'}, eval's reset noise"
          + "".join(f"; {o}" for o in overrides))
    print(f"  first episodes stopped in: {stops}; thresholds {env.thresholds()}")
    print(f"  {int(got.sum())} reached the insert; at the closest approach (mm): world | d_goal | lower end across "
          f"the axis | upper end across | depth left | tilt (deg, over the peg's {1e3 * length:.0f} mm) | on the {hole} (N) | at the insert's start: d_goal | lower end across | upper end across | turned since (deg)")
    for w in np.flatnonzero(got):
        print(f"  {w:3d} | {best[w, 0]:.1f} | {best[w, 1]:.1f} | {best[w, 2]:.1f} | {best[w, 3]:.1f} | {tilt[w]:.1f} | {touch[w]}"
              f" | at the insert's start: {start[w, 0]:.1f} | {start[w, 1]:.1f} | {start[w, 2]:.1f} | turned since: in the "
              f"grasp {turned[w, 0]:.1f}, the palm {turned[w, 1]:.1f}")
    if got.any():
        med = np.median(best[got], 0)
        s0 = np.median(start[got], 0)
        print(f"  median: d_goal {med[0]:.1f}, lower end across {med[1]:.1f}, upper end across {med[2]:.1f}, depth "
              f"left {med[3]:.1f}, tilt {np.median(tilt[got]):.1f} deg; at the insert's start d_goal {s0[0]:.1f}, "
              f"lower end across {s0[1]:.1f}, upper end across {s0[2]:.1f}; turned since: the peg in the grasp "
              f"{np.median(turned[got, 0]):.1f} deg, the palm {np.median(turned[got, 1]):.1f} deg")


if __name__ == "__main__":
    main()
