"""How close a checkpoint's policy brings each object to its align goal in sync, over W worlds (zero initial-pose
noise, the checkpoint's curricula, actions sampled as in training; ZERO_ARMS=1: both arms' residuals zeroed in
align, the prior's arms there). Per object, over the worlds that reached the align segment (medians): the
closest its keypoints came to the goal's (mean keypoint distance, the d_goal of the goal condition, mm) and
that moment's offset from the goal in world axes (mm); how many worlds had both objects within 15 cm (the goal
curriculum's start) and within 5 cm at one step; and how the align segments ended. ZERO_ARMS=0 or 1 with ONE=1:
only that robot's arm (0 left, with the base; 1 right, with the peg).

    [W=16] [ZERO_ARMS=1|ZERO_ARMS=0 or 1 with ONE=1] python docs/results/sync_peg_session25/align_distance.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "sync_lift_session15"))
from policy_io import arms_zeroed, gated, load_policy, zero_noise_env  # noqa: E402

ALIGN = 2  # the sync task's align segment


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n = int(os.environ.get("W", "16"))
    env = zero_noise_env(n, overrides)
    act = load_policy(env, ck, sample=True)
    if os.environ.get("ZERO_ARMS"):
        robots = env.sim.info.robots
        if os.environ.get("ONE") == "1":
            robots = [robots[int(os.environ["ZERO_ARMS"])]]
        act = gated(act, env, lambda seg: seg == ALIGN, arms_zeroed(env, robots))
    objs = [o for _, o in env.subgoals.pairs]
    P = len(objs)
    best = torch.full((n, P), float("inf"))
    offset = torch.zeros(n, P, 3)
    both15, both5 = torch.zeros(n, dtype=torch.bool), torch.zeros(n, dtype=torch.bool)
    seen, ends = torch.zeros(n, dtype=torch.bool), {"completed": 0, "dropped or timed out": 0}
    alive = torch.ones(n, dtype=torch.bool)
    torch.manual_seed(0)
    td = env.reset()
    for _ in range(int(env.prior.duration / env.dt * 3)):
        td["action"] = act(td)
        was = alive & (env.seg == ALIGN)
        nxt = env.step(td)["next"]
        done = nxt["done"].reshape(-1)
        ends["completed"] += int((was & (env.seg > ALIGN)).sum())
        ends["dropped or timed out"] += int((was & done).sum())
        in_align = was & ~done  # in align at this step's start, and not reset by its end (a completion counts)
        seen |= in_align
        if in_align.any():
            r = env.reader.read()
            align = torch.full_like(env.seg, ALIGN)
            pq = env.subgoals.quantities(r, align)
            closer = in_align.unsqueeze(1) & (pq.d_goal < best)
            best = torch.where(closer, pq.d_goal, best)
            for j, o in enumerate(objs):
                off = (r.kp[o] - env.prior.goals[o][align]).mean(1)  # [N, 3]
                offset[:, j] = torch.where(closer[:, j:j + 1], off, offset[:, j])
            both15 |= in_align & (pq.d_goal < 0.15).all(1)
            both5 |= in_align & (pq.d_goal < 0.05).all(1)
        alive &= ~done
        if not alive.any():
            break
        td = nxt.clone()
    print(f"{ck}: {int(seen.sum())} of {n} worlds reached align; both objects within 15 cm in {int(both15.sum())}, "
          f"within 5 cm in {int(both5.sum())}; align segments {ends}")
    for j, o in enumerate(objs):
        if seen.any():
            off = (1e3 * offset[seen, j].median(0).values).round().tolist()
            print(f"  {o}: closest to its goal {1e3 * float(best[seen, j].median()):.0f} mm median "
                  f"(min {1e3 * float(best[seen, j].min()):.0f}); offset then (x, y, z) {off} mm")


if __name__ == "__main__":
    main()
