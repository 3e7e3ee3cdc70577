"""Which of the reach's two conditions stops a policy: W randomized worlds of CPU MuJoCo (eval's reset noise), the
checkpoint's mean action and curricula (its trained thresholds).
Over each world's reach segment SEG (default: the task's first reach; async's handle: SEG=5), for its acting pair: the closest the palm came to its reach target (mm), the smallest palm turn
from the demo's (deg), the closest it came while the turn was under the threshold, and how the segment ended
(reached; or the time it ran to, and "early" where the episode ended before the segment's timeout: an object dropped,
fallen or knocked over, or a fault; async_cpu_session35/handle_topple.py says which). A world whose palm comes within delta_reach only while turned past
delta_reach_rot is stopped by the turn; one that never comes within delta_reach, by the position. ZERO=1: the
prior alone (zero residual; the checkpoint only sets the curricula).

    [W=20] [TASK=single_one_step] [PROCESSED=.bench/processed_<TASK>_smooth] [SEG=<first reach>] [ZERO=1] \\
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

from demobot.envs.subgoals import REACH  # noqa: E402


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
    stages = env.prior.seg_stage.tolist()
    seg = int(os.environ["SEG"]) if "SEG" in os.environ else stages.index(REACH)
    if stages[seg] != REACH:
        sys.exit(f"reach_gate.py: SEG={seg} is not a reach segment of {task} (reach segments: "
                 f"{[i for i, s in enumerate(stages) if s == REACH]})")
    pairs = [p for p in range(len(env.subgoals.pairs)) if bool(env.subgoals.active[seg, p])]  # the reach needs each
    robot = env.sim.info.robots[env.subgoals.pairs[pairs[0]][0]]
    arm = torch.as_tensor(robot.actuator_ids[:robot.n_arm])
    obj = env.subgoals.pairs[pairs[0]][1]  # the acting pair's object (single-arm: the peg)
    print(f"  segment {seg}: {obj} by {robot.name}")
    early = np.zeros(n, dtype=bool)  # the episode ended in the segment before its timeout, not reached
    seg_timeout = float(env.seg_timeout[seg])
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
        d = pq.d_h2o[:, pairs].max(1).values.cpu().numpy()  # the reach completes when each acting pair's does
        rot = pq.rot_h2o[:, pairs].max(1).values.cpu().numpy() if pq.rot_h2o is not None else np.zeros(n)
        done = nxt["done"].reshape(-1).cpu()
        for w in range(n):
            if not running[w] or int(seg_before[w]) != seg:
                if running[w] and (bool(done[w]) or int(seg_before[w]) > seg):  # ended before it got to SEG
                    running[w] = False
                continue
            best_d[w], best_rot[w] = min(best_d[w], 1e3 * d[w]), min(best_rot[w], math.degrees(rot[w]))
            if rot[w] < rot_lim:
                best_both[w] = min(best_both[w], 1e3 * d[w])
            if int(env.seg[w]) != seg or bool(done[w]):
                ended[w], reached[w], at_clip[w] = float(t_before[w]) + env.dt, int(env.seg[w]) == seg + 1, pinned[w]
                early[w] = bool(done[w]) and not reached[w] and float(t_before[w]) + env.dt <= seg_timeout
                touch[w] = touching(contact_forces(env, w)[obj])
                running[w] = False
        if not running.any():
            break
        td = nxt.clone()
    print("  world | reached | ended (s) | closest palm (mm) | smallest turn (deg) | closest with the turn under the "
          f"threshold (mm) | arm joints at the residual's clip ({clip} rad) as it ended | contacts on the {obj} then (N)")
    got = ~np.isnan(ended)  # the worlds whose episode got to segment SEG
    for w in np.flatnonzero(got):
        how = "yes" if reached[w] else ("no, early" if early[w] else "no ")
        print(f"  {w:3d} | {how:3s} | {ended[w]:5.2f} | {best_d[w]:6.1f} | {best_rot[w]:5.1f} | "
              f"{best_both[w]:6.1f} | {at_clip[w]} of {len(arm)} | {touch[w]}")
    reached, early, best_d = reached[got], early[got], best_d[got]
    miss = ~reached & ~early  # ran to the timeout
    by_turn = miss & (best_d < 1e3 * d_reach)  # near enough at some step, but only turned past the threshold
    never = miss & ~by_turn
    print(f"  {int(got.sum())} of {n} got to segment {seg}; {int(reached.sum())} reached; {int(early.sum())} ended early (an object dropped, "
          f"fallen or knocked over, or a fault); of the {int(miss.sum())} that ran to the timeout, {int(by_turn.sum())} came "
          f"within {1e3 * d_reach:.0f} mm only turned past the threshold and {int(never.sum())} never came within it "
          f"(their closest: median {np.median(best_d[never]) if never.any() else math.nan:.1f} mm)")

if __name__ == "__main__":
    main()
