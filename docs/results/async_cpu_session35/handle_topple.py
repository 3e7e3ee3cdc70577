"""What ends async's episodes in the handle's reach: W randomized worlds of CPU MuJoCo (eval's reset noise), the
checkpoint's mean action and curricula (its trained thresholds). From reset until the world's episode leaves
segment SEG (default 5, reach_handle) or ends: the first step at which each robot or the other object touches the
handle with TOUCH_N newtons (segment, time), the first step at which the handle's highest keypoint is DROP (default 5 mm) below where it
stood at reset (segment, time, what touches it then), how far it had sunk as SEG began, and how SEG ended: on to
the next segment, the timeout, or an early end with each object's sink below its reset height and its lowest
keypoint's height above the table then (env.topple_drop: a 3-cm sink outside goal segments; env.fall_height: below
the table). ZERO=<robot> (e.g. left): that robot's arm residual zeroed from segment SEG on, its arm on the prior.

    [W=32] [TASK=async] [PROCESSED=.bench/processed_async] [SEG=5] [DROP=0.005] [TOUCH_N=0.01] [ZERO=left] \\
        python docs/results/async_cpu_session35/handle_topple.py <checkpoint.pt> [overrides]
"""
import math
import os
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import torch

for sub in ("sync_lift_session15", "sync_drift_session31"):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / sub))
from drift import contact_forces, touching  # noqa: E402
from policy_io import arms_zeroed, load_ppo, sync_env  # noqa: E402

TOUCH_N = float(os.environ.get("TOUCH_N", "0.01"))  # a first touch: any contact pressing with this much (N)


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n, task = int(os.environ.get("W", "32")), os.environ.get("TASK", "async")
    seg_to, drop = int(os.environ.get("SEG", "5")), float(os.environ.get("DROP", "0.005"))
    env = sync_env(n, overrides, os.environ.get("PROCESSED", f".bench/processed_{task}"), noise=True, task=task)
    ppo = load_ppo(env, ck)
    zero = [r for r in env.sim.info.robots if r.name == os.environ.get("ZERO")]
    keep = arms_zeroed(env, zero)
    obj = env.subgoals.pairs[env.subgoals.active[seg_to].nonzero()[0, 0]][1]  # the object segment SEG reaches for
    k = env.reader.objects.index(obj)
    labels = [s.label for s in env.task.segments]
    print(f"{ck}: {n} worlds of {task}, the mean; until segment {seg_to} ({labels[seg_to]}); the {obj} sinking "
          f"{1e3 * drop:.0f} mm" + "".join(f"; {o}" for o in overrides)
          + (f"; the {zero[0].name} arm's residual zeroed from segment {seg_to} on" if zero else ""))
    first_touch = [{} for _ in range(n)]  # group -> (segment, s into it)
    sank_at = [None] * n  # (segment, s into it, contacts then)
    sunk = np.full(n, np.nan)  # mm the handle's top had sunk as SEG began
    ended = ["-"] * n
    names = env.reader.objects
    started = np.zeros(n, dtype=bool)
    running = np.ones(n, dtype=bool)
    td = env.reset()
    prev_fall = np.zeros(n)
    for _ in range(int(env.prior.duration / env.dt * 4)):
        td["action"] = ppo.act_inference(td["observation"])
        td["action"] = torch.where((env.seg >= seg_to).unsqueeze(1), td["action"] * keep, td["action"])
        seg_before, t_before = env.seg.clone(), env.seg_t.clone()
        nxt = env.step(td)["next"]
        done = nxt["done"].reshape(-1).cpu().numpy()
        rd = env.reader.read()
        sink_all = (env.top_start - env._keypoint_z(rd, torch.amax)).cpu().numpy()  # [N, objects] m
        low_all = (env._keypoint_z(rd, torch.amin) - env.subgoals.table_top).cpu().numpy()
        fall = sink_all[:, k]
        for w in np.flatnonzero(running):
            s, t = int(seg_before[w]), float(t_before[w]) + env.dt  # s into the segment at this step's end
            if s == seg_to and not started[w]:
                started[w], sunk[w] = True, 1e3 * prev_fall[w]
            forces = contact_forces(env, w)[obj]
            for g, f in forces.items():
                if g != "table" and f >= TOUCH_N and g not in first_touch[w]:
                    first_touch[w][g] = (s, t)
            if sank_at[w] is None and fall[w] > drop:
                sank_at[w] = (s, t, touching(forces))
            if done[w] or int(env.seg[w]) > seg_to:
                if int(env.seg[w]) > seg_to:
                    ended[w] = f"reached {t:.2f}"
                elif s < seg_to:
                    ended[w] = f"ended in segment {s}"
                elif t > float(env.seg_timeout[seg_to]):
                    ended[w] = f"timeout {t:.2f}"
                else:
                    state = " ".join(f"{o} sunk {1e3 * sink_all[w, j]:.0f} low {1e3 * low_all[w, j]:.0f}"
                                     for j, o in enumerate(names))
                    ended[w] = f"ended {t:.2f}: {state} ({'; '.join(f'{o}: {touching(contact_forces(env, w)[o])}' for o in names)})"
                running[w] = False
        if not running.any():
            break
        prev_fall = fall.copy()
        td = nxt.clone()
    print(f"  world | how far | first touches of the {obj} (segment, s into it) | {obj} sunk {1e3 * drop:.0f} mm at (segment, s, "
          f"contacts then, N) | sunk as segment {seg_to} began (mm)")
    for w in range(n):
        touch = ", ".join(f"{g} {s}/{t:.2f}" for g, (s, t) in sorted(first_touch[w].items(), key=lambda x: x[1])) or "-"
        at = "-" if sank_at[w] is None else f"{sank_at[w][0]}/{sank_at[w][1]:.2f} {sank_at[w][2]}"
        print(f"  {w:3d} | {ended[w]} | {touch} | {at} | {sunk[w]:.1f}")
    got = ~np.isnan(sunk)
    kind = [e.split()[0] if not e.startswith("ended in") else "before" for e in ended]
    early = [w for w in range(n) if kind[w] == "ended"]
    first = Counter(min(first_touch[w].items(), key=lambda x: x[1])[0] if first_touch[w] else "none seen" for w in early)
    print(f"  {int(got.sum())} of {n} got to segment {seg_to}; as it began the {obj} had sunk a median "
          f"{np.median(sunk[got]) if got.any() else math.nan:.1f} mm, past env.topple_drop "
          f"({1e3 * env.cfg.topple_drop:.0f} mm) in {int((sunk[got] > 1e3 * env.cfg.topple_drop).sum())}. Segment {seg_to} "
          f"ended: reached {kind.count('reached')}, timeout {kind.count('timeout')}, early {len(early)}; the first to "
          f"touch the {obj} in those {len(early)}: {dict(first)}")

if __name__ == "__main__":
    main()
