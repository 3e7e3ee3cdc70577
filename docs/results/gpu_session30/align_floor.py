"""Where sync's align stops short of 2 mm: one world from the demo's object poses (no reset noise, CPU MuJoCo is
deterministic), the checkpoint's mean action (eval's), delta_goal at 2 mm. Through the align segment, every
STRIDE control steps: each object's distance to its align goal (mean keypoint distance, what delta_goal is
compared with), split into the keypoints' centroid offset (translation) and what is left (rotation), and each
arm's residual (policy mean, rad) against the clip: its largest joint and how many of its 7 joints sit beyond.
So it tells a floor (the distance flat while the arm is inside its clip), a clip (the arm pinned at it) and a
clock (still closing when the segment times out) apart.

    [STRIDE=10] python docs/results/gpu_session30/align_floor.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "sync_lift_session15"))
from policy_io import load_ppo, set_delta_goal, zero_noise_env  # noqa: E402

ALIGN = 2  # sync: reach, lift, align, pre_insert, insert


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    stride = int(os.environ.get("STRIDE", "10"))
    env = zero_noise_env(1, overrides)
    ppo = load_ppo(env, ck)
    set_delta_goal(env, 0.002)  # eval's final threshold
    clip = float(env.cfg.residual_clip)
    objs = [o for _, o in env.subgoals.pairs]
    arms = [(r.name, torch.as_tensor(r.actuator_ids[:r.n_arm])) for r in env.sim.info.robots]
    print(f"{ck}: one world, the mean, delta_goal 2 mm, residual clip {clip} rad, {' '.join(overrides)}")
    print("  t in align (s) | " + " | ".join(f"{o}: d / centroid / rest (mm)" for o in objs) + " | "
          + " | ".join(f"{n} arm: max |a| (rad), beyond clip" for n, _ in arms))
    td = env.reset()
    t_align = 0
    for _ in range(int(env.prior.duration / env.dt * 3)):
        a = ppo.act_inference(td["observation"])
        td["action"] = a
        seg = int(env.seg[0])
        nxt = env.step(td)["next"]
        if seg == ALIGN:
            ended = int(env.seg[0]) != ALIGN or bool(nxt["done"][0])  # completed, or the episode ended
            if t_align % stride == 0 or ended:
                r = env.reader.read()
                cells = []
                for o in objs:
                    off = r.kp[o][0] - env.subgoals.prior.goals[o][ALIGN]  # [K, 3]
                    d = float(off.norm(dim=-1).mean())
                    centroid = off.mean(0)
                    cells.append(f"{1e3 * d:5.1f} / {1e3 * float(centroid.norm()):5.1f} / "
                                 f"{1e3 * float((off - centroid).norm(dim=-1).mean()):5.1f}")
                for _, ids in arms:
                    arm = a[0, ids].abs()
                    cells.append(f"{float(arm.max()):.3f}, {int((arm > clip).sum())} of {len(ids)}")
                print(f"  {t_align * env.dt:5.2f} | " + " | ".join(cells))
            t_align += 1
            if ended:
                print(f"  align ended after {t_align * env.dt:.2f} s (timeout {float(env.seg_timeout[ALIGN]):.2f} s): "
                      f"{'completed' if int(env.seg[0]) > ALIGN else 'episode ended'}")
                break
        elif seg > ALIGN or bool(nxt["done"][0]):
            print(f"  the episode ended in segment {seg} before the align")
            break
        td = nxt.clone()


if __name__ == "__main__":
    main()
