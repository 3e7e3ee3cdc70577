"""Where the base goes in sync's insert: one world from the demo's object poses, the checkpoint's mean action, the goal threshold at DELTA_GOAL. Every STRIDE control steps of the
pre-insert and the insert, in world axes (mm): the base's and the peg's keypoint centroids minus their segment
goal's; the peg's centroid relative to the base's minus the goal's relative one (what the insert needs: the
peg in the hole however the base moved); each object relative to its hand's palm minus that at the pre-insert's
end (a slip in the grasp; zero: the arm carried it); the normal forces on the base (N). Also, once, the demo's own base motion from the pre-insert's goal to the
insert's.

    [STRIDE=10] [DELTA_GOAL=0.0067] [PROCESSED=.bench/processed_sync_smooth] \
        python docs/results/gpu_session37/base_drift.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "sync_lift_session15"))
sys.path.insert(0, str(HERE.parent / "sync_drift_session31"))
sys.path.insert(0, str(HERE.parent / "gpu_session32"))
from drift import contact_forces, touching  # noqa: E402
from insert import INSERT, PRE_INSERT  # noqa: E402
from policy_io import load_ppo, set_delta_goal, zero_noise_env  # noqa: E402


def fmt(v: np.ndarray) -> str:
    return "(" + ", ".join(f"{1e3 * x:6.1f}" for x in v) + ")"


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    stride = int(os.environ.get("STRIDE", "10"))
    env = zero_noise_env(1, overrides, os.environ.get("PROCESSED", ".bench/processed_sync_smooth"))
    ppo = load_ppo(env, ck)
    set_delta_goal(env, float(os.environ.get("DELTA_GOAL", "0.0067")))
    goals = {o: {s: env.subgoals.prior.goals[o][s].cpu().numpy() for s in (PRE_INSERT, INSERT)} for o in ("base", "peg")}
    print(f"{ck}: one world, the mean, {' '.join(overrides)}")
    print(f"  the demo's base from the pre-insert's goal to the insert's: {fmt(goals['base'][INSERT].mean(0) - goals['base'][PRE_INSERT].mean(0))} mm; "
          f"the peg's: {fmt(goals['peg'][INSERT].mean(0) - goals['peg'][PRE_INSERT].mean(0))} mm")
    hand = {o: r for r, o in env.subgoals.pairs}
    print("  segment | t (s) | base - goal (x, y, z) mm | peg - goal | (peg - base) - goal's | base - palm, change | "
          "peg - palm, change | forces on the base (N)")
    grip0 = None
    td, last, t_seg = env.reset(), None, 0
    for _ in range(int(env.prior.duration / env.dt * 4)):
        td["action"] = ppo.act_inference(td["observation"])
        seg = int(env.seg[0])
        nxt = env.step(td)["next"]
        done = bool(nxt["done"][0])
        t_seg = t_seg + 1 if seg == last else 1
        last = seg
        if seg >= PRE_INSERT and (t_seg % stride == 0 or done or int(env.seg[0]) != seg):
            rd = env.reader.read()
            c = {o: rd.kp[o][0].cpu().numpy().mean(0) for o in ("base", "peg")}
            g = {o: goals[o][seg].mean(0) for o in c}
            rel = (c["peg"] - c["base"]) - (g["peg"] - g["base"])
            grip = np.stack([c[o] - rd.palm[0, hand[o]].cpu().numpy() for o in ("base", "peg")])
            if grip0 is None or seg == PRE_INSERT:
                grip0 = grip
            print(f"  {['pre_insert', 'insert'][seg - PRE_INSERT]} | {t_seg * env.dt:4.2f} | {fmt(c['base'] - g['base'])} | "
                  f"{fmt(c['peg'] - g['peg'])} | {fmt(rel)} | {fmt(grip[0] - grip0[0])} | {fmt(grip[1] - grip0[1])} | {touching(contact_forces(env)['base'])}")
        if done:
            print(f"  the episode ended in segment {seg}")
            return
        td = nxt.clone()


if __name__ == "__main__":
    main()
