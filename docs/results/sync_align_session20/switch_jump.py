"""What changes at the lift -> align switch for each world that makes it (one episode per world, the eval's
randomized initial poses): the jump of the prior's joint targets a_demo and of the policy's clipped residual
on the base's hand (left arm and fingers), the time the lift took against its demo duration, and whether
the base was lost within 0.4 s (learning_log.md, session 20).

    python docs/results/sync_align_session20/switch_jump.py CKPT [N] [hydra overrides...]
"""
import sys

import torch
from trace_align import build  # this folder is on sys.path when run as a script


def main(ckpt, n="64", *overrides):
    env, ppo, drop_height = build(ckpt, int(n), list(overrides))
    rb = env.sim.info.robots[0]  # the left robot holds the base
    arm = torch.as_tensor(rb.actuator_ids[:rb.n_arm])
    hand = torch.as_tensor(rb.actuator_ids[rb.n_arm:])
    clip = env.cfg.residual_clip or float("inf")
    lift_demo_s = float(env.prior.seg_duration[1])
    done = torch.zeros(env.n, dtype=torch.bool)
    prev = {}  # world -> (a_demo, residual, lift time) on its last lift step
    rows = {}
    td = env.reset()
    for step in range(20000):
        if bool(done.all()):
            break
        seg = env.seg.clone()
        with torch.no_grad():
            td["action"] = ppo.act_inference(td["observation"])
        res, a_demo, t_seg = td["action"].clamp(-clip, clip), env.demo_action(), env.seg_t.clone()
        for w in torch.nonzero(~done).flatten().tolist():
            if seg[w] == 1:
                prev[w] = (a_demo[w].clone(), res[w].clone(), float(t_seg[w]))
            elif seg[w] == 2 and w in prev and w not in rows:
                a0, r0, t_lift = prev[w]
                rows[w] = {"t_lift": t_lift, "start": step,
                           "demo_arm": float((a_demo[w, arm] - a0[arm]).abs().max()),
                           "demo_hand": float((a_demo[w, hand] - a0[hand]).abs().max()),
                           "res_arm": float((res[w, arm] - r0[arm]).abs().max()),
                           "res_hand": float((res[w, hand] - r0[hand]).abs().max())}
        out = env.step(td)
        rd = env.reader.read()
        base_h = rd.kp["base"][..., 2].min(-1).values - env.subgoals.table_top
        fin = out["next", "done"].reshape(env.n) & ~done
        for w in torch.nonzero(fin).flatten().tolist():
            if w in rows and "lost" not in rows[w]:
                rows[w]["lost"] = bool(base_h[w] < drop_height) and (step - rows[w]["start"]) * env.dt <= 0.4
        done |= fin
        td = out["next"].clone()
    print(f"checkpoint {ckpt}; {len(rows)} of {env.n} worlds switch from lift to align; lift demo duration "
          f"{lift_demo_s:.2f} s; max |jump| over the left arm / fingers (rad)")
    print("world | lift took (s) | a_demo arm | a_demo fingers | residual arm | residual fingers | base lost <= 0.4 s")
    for w, r in sorted(rows.items()):
        print(f"{w} | {r['t_lift']:.2f} | {r['demo_arm']:.3f} | {r['demo_hand']:.3f} | {r['res_arm']:.3f} | "
              f"{r['res_hand']:.3f} | {r.get('lost', False)}")
    for lost in (True, False):
        sel = [r for r in rows.values() if r.get("lost", False) == lost]
        if sel:
            med = {k: torch.tensor([r[k] for r in sel]).median().item() for k in sel[0] if k not in ("start", "lost")}
            print(f"lost={lost}: {len(sel)} worlds, medians " + ", ".join(f"{k} {v:.3f}" for k, v in med.items()))


if __name__ == "__main__":
    main(*sys.argv[1:])
