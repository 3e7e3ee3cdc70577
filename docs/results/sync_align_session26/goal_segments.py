"""How far sync gets past the lift when the arms follow the prior in the goal segments: W worlds at the demo's
object poses, the checkpoint's policy (sampled, as in training) until the align, then in every goal segment
the arms' residuals zeroed (ZERO_ARMS=right: only the right
arm's, the peg's; ZERO_ARMS=0: none) and, with the override ``env.hold_squeeze=RAD``, the grip
squeezed. Per goal segment (align, pre_insert, insert): how many worlds entered it and completed it at the
checkpoint's delta_goal (the goal curriculum's), and the closest each object's keypoints came to that segment's
goal (mean keypoint distance, mm, median over the worlds that entered).

DELTA_GOAL=M sets the goal curriculum's threshold instead (m; 0.002 is its end, what eval's final thresholds use).
PROCESSED=<dir> another processed demo (.bench/processed_sync_smooth: the alignment since session 31).
SAMPLE=0 acts with the policy's mean instead of a draw (what eval does), so the precision it reports is the
policy's own, without training's exploration noise.

    [W=16] [ZERO_ARMS=0|right] [DELTA_GOAL=0.05] [SAMPLE=0] [PROCESSED=<dir>] python docs/results/sync_align_session26/goal_segments.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "sync_lift_session15"))
from policy_io import arms_zeroed, gated, load_policy, set_delta_goal, zero_noise_env  # noqa: E402

FIRST_GOAL = 2  # sync: reach, lift, then the goal segments align, pre_insert, insert


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n = int(os.environ.get("W", "16"))
    env = zero_noise_env(n, overrides, os.environ.get("PROCESSED", ".bench/processed_sync"))
    sample = os.environ.get("SAMPLE", "1") != "0"
    policy = load_policy(env, ck, sample=sample)
    if os.environ.get("DELTA_GOAL"):  # metres: the goal curriculum set there instead of the checkpoint's
        set_delta_goal(env, float(os.environ["DELTA_GOAL"]))
    which = os.environ.get("ZERO_ARMS", "1")
    robots = {"1": env.sim.info.robots, "0": [], "right": env.sim.info.robots[1:]}[which]
    act = gated(policy, env, lambda seg: seg >= FIRST_GOAL, arms_zeroed(env, robots))
    S = env.prior.num_segments
    objs = [o for _, o in env.subgoals.pairs]
    entered, completed = torch.zeros(S, dtype=torch.long), torch.zeros(S, dtype=torch.long)
    best = torch.full((S, n, len(objs)), float("inf"))
    alive = torch.ones(n, dtype=torch.bool)
    torch.manual_seed(0)
    td = env.reset()
    seen = torch.zeros(S, n, dtype=torch.bool)
    for _ in range(int(env.prior.duration / env.dt * 3)):
        td["action"] = act(td)
        seg = env.seg.clone()
        nxt = env.step(td)["next"]
        done = nxt["done"].reshape(-1)
        was = alive & (seg >= FIRST_GOAL)
        for s in range(FIRST_GOAL, S):
            here = was & (seg == s)
            seen[s] |= here
            completed[s] += int((here & ((env.seg > s) | (nxt["done"].reshape(-1) & env.success))).sum())
            if (here & ~done).any():
                pq = env.subgoals.quantities(env.reader.read(), torch.full_like(env.seg, s))
                best[s] = torch.where((here & ~done).unsqueeze(1), torch.minimum(best[s], pq.d_goal), best[s])
        alive &= ~done
        if not alive.any():
            break
        td = nxt.clone()
    entered = seen.sum(1)
    th = env.thresholds()["delta_goal"]
    arms = {"1": "both arms on the prior", "0": "the policy's arms", "right": "the right arm on the prior"}[which]
    print(f"{ck}: {arms} in the goal segments ({'sampled' if sample else 'the mean'}), delta_goal {1e3 * th:.1f} mm, {' '.join(overrides)}")
    for s in range(FIRST_GOAL, S):
        m = seen[s]
        close = ", ".join(f"{o} {1e3 * float(best[s, m, j].median()):.0f} mm" for j, o in enumerate(objs)) if m.any() else "-"
        print(f"  {env.prior.labels[s]}: entered {int(entered[s])} of {n}, completed {int(completed[s])}; closest (median) {close}")


if __name__ == "__main__":
    main()
