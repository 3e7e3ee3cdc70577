"""Which of the reach's two conditions stops a single-arm policy: W randomized worlds of CPU MuJoCo (eval's reset
noise), the checkpoint's mean action and curricula (its trained thresholds).
Over each world's first reach segment: the closest the palm came to its reach target (mm), the smallest palm turn
from the demo's (deg), the closest it came while the turn was under the threshold, and how the segment ended
(reached, or the time it ran to). A world whose palm comes within delta_reach only while turned past
delta_reach_rot is stopped by the turn; one that never comes within delta_reach, by the position. ZERO=1: the
prior alone (zero residual; the checkpoint only sets the curricula).

    [W=20] [TASK=single_one_step] [PROCESSED=.bench/processed_single_one_step_smooth] [ZERO=1] \\
        python docs/results/single_arm_cpu_session34/reach_gate.py <checkpoint.pt> [overrides]
"""
import math
import os
import sys
from pathlib import Path

import numpy as np
import torch

for sub in ("sync_lift_session15", "sync_drift_session31"):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / sub))
from drift import contact_forces, touching  # noqa: E402
from policy_io import load_ppo, sync_env  # noqa: E402


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n, task = int(os.environ.get("W", "20")), os.environ.get("TASK", "single_one_step")
    env = sync_env(n, overrides, os.environ.get("PROCESSED", f".bench/processed_{task}_smooth"), noise=True, task=task)
    ppo = load_ppo(env, ck)
    zero = os.environ.get("ZERO") == "1"
    th = env.thresholds()
    d_reach, d_rot = float(th["delta_reach"]), th.get("delta_reach_rot")
    rot_lim = math.inf if d_rot is None else float(d_rot)
    print(f"{ck}: {n} worlds of {task}, {'zero residual (the prior)' if zero else 'the mean'}; delta_reach {1e3 * d_reach:.0f} mm, delta_reach_rot "
          f"{'-' if d_rot is None else f'{math.degrees(rot_lim):.0f} deg'}")
    best_d, best_rot, best_both = (np.full(n, np.inf) for _ in range(3))
    ended = np.full(n, np.nan)  # s into the reach at which it ended (reached or not)
    touch = ["-"] * n  # what presses on the object as the reach ends (N)
    at_clip = np.zeros(n, dtype=int)  # the arm joints whose residual is at env.residual_clip as the reach ends
    clip = env.cfg.residual_clip
    arm = torch.as_tensor(env.sim.info.robots[0].actuator_ids[:env.sim.info.robots[0].n_arm])
    obj = env.subgoals.pairs[0][1]  # the first pair's object (single-arm: the peg)
    reached = np.zeros(n, dtype=bool)
    running = torch.ones(n, dtype=torch.bool)
    td = env.reset()
    for _ in range(int(env.prior.duration / env.dt * 4)):
        td["action"] = ppo.act_inference(td["observation"])
        if zero:
            td["action"] = torch.zeros_like(td["action"])
        pinned = (td["action"][:, arm].abs() >= 0.99 * clip).sum(1).cpu().numpy() if clip else np.zeros(n, dtype=int)
        seg_before, t_before = env.seg.clone(), env.seg_t.clone()
        nxt = env.step(td)["next"]
        pq = env.subgoals.quantities(env.reader.read(), seg_before)
        d = pq.d_h2o.min(1).values.cpu().numpy()  # one hand: the pair's; several: the worse reads as min of each
        rot = pq.rot_h2o.max(1).values.cpu().numpy() if pq.rot_h2o is not None else np.zeros(n)
        done = nxt["done"].reshape(-1).cpu()
        for w in range(n):
            if not running[w] or int(seg_before[w]) != 0:
                continue
            best_d[w], best_rot[w] = min(best_d[w], 1e3 * d[w]), min(best_rot[w], math.degrees(rot[w]))
            if rot[w] < rot_lim:
                best_both[w] = min(best_both[w], 1e3 * d[w])
            if int(env.seg[w]) != 0 or bool(done[w]):
                ended[w], reached[w], at_clip[w] = float(t_before[w]) + env.dt, int(env.seg[w]) == 1, pinned[w]
                touch[w] = touching(contact_forces(env, w)[obj])
                running[w] = False
        if not running.any() or not bool((env.seg == 0).any()):
            break
        td = nxt.clone()
    print("  world | reached | ended (s) | closest palm (mm) | smallest turn (deg) | closest with the turn under the "
          f"threshold (mm) | arm joints at the residual's clip ({clip} rad) as it ended | contacts on the {obj} then (N)")
    for w in range(n):
        print(f"  {w:3d} | {'yes' if reached[w] else 'no ':3s} | {ended[w]:5.2f} | {best_d[w]:6.1f} | {best_rot[w]:5.1f} | "
              f"{best_both[w]:6.1f} | {at_clip[w]} of {len(arm)} | {touch[w]}")
    miss = ~reached
    by_turn = miss & (best_d < 1e3 * d_reach)  # near enough at some step, but only turned past the threshold
    print(f"  {int(reached.sum())} of {n} reached; of the {int(miss.sum())} that did not, {int(by_turn.sum())} came within "
          f"{1e3 * d_reach:.0f} mm only turned past the threshold and {int((miss & ~by_turn).sum())} never came within it "
          f"(their closest: median {np.median(best_d[miss & ~by_turn]) if (miss & ~by_turn).any() else math.nan:.1f} mm)")


if __name__ == "__main__":
    main()
