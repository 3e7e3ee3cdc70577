"""What a trained sync policy does in the align segment: one episode in each of N randomized worlds (the eval's
initial poses), and for every world that starts align, per object: d_goal (keypoints to the align sub-goal) at
the segment's start, its minimum and at the end, the object's height above the table, how far it slipped in
its hand (palm-to-object distance change), and how the segment ended (learning_log.md, session 20).

    python docs/results/sync_align_session20/trace_align.py CKPT [N] [hydra overrides...] > trace.txt

Writes a table per world and a summary; ``TRACE_JSON=path`` also writes the per-step series of the worlds
that started align (for plot_align.py; ``.json.gz`` compressed). ``ALIGN_ARM_SCALE=0`` runs the counterfactual
where both arms follow the prior's joint targets alone once in align (the fingers keep the policy's residual).
"""
import gzip
import json
import os
import sys

import mujoco
import numpy as np
import torch
from hydra import compose, initialize_config_dir

from demobot import plugin_loader
from demobot.app import CONF_DIR
from demobot.envs.build import make_env
from demobot.rl.checkpoint import load_checkpoint
from demobot.rl.ppo import PPO
from demobot.rl.trainer import ppo_config

BASE = ["+task=sync", "sim=mujoco", "scene_file=.bench/train_sync_scene.pkl", "train.processed=.bench/processed_sync",
        "plugins.modules=[plugins.lift_progress]", "+reward_term=lift_progress", "reward_term.lift_progress.height=0.05"]


def build(ckpt: str, n: int, overrides: list[str]):
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=BASE + overrides)
    plugin_loader.load_all(cfg.plugins.modules, [os.getcwd()])  # plugins.paths needs a Hydra run
    reset = {"name": "initial", "pos_noise": cfg.reset.pos_noise, "rot_noise": cfg.reset.rot_noise}
    env = make_env(cfg, n, cfg.train.processed, reset_cfg=reset)
    state = load_checkpoint(ckpt)
    ppo = PPO(env.obs_dim, env.nu, ppo_config(cfg), env.device)
    ppo.load_state_dict(state["ppo"])
    for k, cur in env.c.curricula.items():  # the thresholds training had got to (goal 5 cm)
        if k in state.get("env", {}).get("curricula", {}):
            cur.load_state_dict(state["env"]["curricula"][k])
    return env, ppo, float(cfg.env.drop_height)


def trace(env, ppo, align: int = 2):
    """Step every world through one episode; per world that starts segment ``align``, its series there."""
    n, pairs = env.n, env.subgoals.pairs
    m = env.sim.model
    prior_pose = mujoco.MjData(m)  # the robot at the prior's joint targets, objects where they are
    adr = np.asarray(env.sim.info.actuator_qpos_adr)
    palm_bodies = [env.sim.info.robots[r].palm_body for r, _ in pairs]
    robots = [env.sim.info.robots[r] for r, _ in pairs]
    arm_ids = [torch.as_tensor(rb.actuator_ids[:rb.n_arm], dtype=torch.long) for rb in robots]
    clip = env.cfg.residual_clip or float("inf")
    # ALIGN_ARM_SCALE=0: the counterfactual where, in align, the arms follow the prior's joint targets alone
    # (their residuals scaled by this factor; the fingers keep the policy's)
    arm_scale = float(os.environ.get("ALIGN_ARM_SCALE", "1"))
    all_arms = torch.cat(arm_ids)
    done = torch.zeros(n, dtype=torch.bool)
    series = {w: [] for w in range(n)}  # per step in align: (d_goal [P], height [P], palm-object [P], palm - prior's [P, 3])
    ended = {}
    td = env.reset()
    steps = 0
    while not bool(done.all()) and steps < 20000:
        seg = env.seg.clone()
        with torch.no_grad():
            td["action"] = ppo.act_inference(td["observation"])
        if arm_scale != 1.0:
            sel = torch.nonzero(seg == align).flatten()[:, None]
            td["action"][sel, all_arms] = td["action"][sel, all_arms].clamp(-clip, clip) * arm_scale
        residual = td["action"].clamp(-clip, clip)
        out = env.step(td)
        rd = env.reader.read()
        pq = env.subgoals.quantities(rd, seg)
        palms = env.subgoals.palms(rd)
        grip = torch.stack([torch.linalg.norm(palms[:, p] - rd.com[o], dim=-1) for p, (_, o) in enumerate(pairs)], 1)
        fin = out["next", "done"].reshape(n) & ~done
        in_align = torch.nonzero((seg == align) & ~done).flatten().tolist()
        if in_align:
            qpos, target = env.sim.get("qpos").double().numpy(), env.demo_action().double().numpy()
        for w in in_align:
            prior_pose.qpos[:] = qpos[w]
            prior_pose.qpos[adr] = target[w]
            mujoco.mj_kinematics(m, prior_pose)
            off = [(palms[w, p].double().numpy() - prior_pose.xpos[b]).tolist() for p, b in enumerate(palm_bodies)]
            arm = [residual[w, ix].tolist() for ix in arm_ids]  # each pair's arm residual, rad
            series[w].append((pq.d_goal[w].tolist(), pq.height[w].tolist(), grip[w].tolist(), off, arm))
        for w in torch.nonzero(fin).flatten().tolist():
            ended[w] = {"seg": int(seg[w]), "next_seg": int(env.seg[w]), "success": bool(env.success[w]),
                        "height": pq.height[w].tolist(), "t": steps * env.dt}
        done |= fin
        td = out["next"].clone()
        steps += 1
    return series, ended


def outcome(e: dict, s: list, drop_height: float, names: list[str], t_limit: float, dt: float) -> str:
    if e["next_seg"] > 2:
        return "completed"
    low = [names[p] for p, h in enumerate(e["height"]) if h < drop_height]
    if low:
        return "dropped " + "+".join(low)
    return "timeout" if len(s) * dt >= t_limit - 2 * dt else "ended (other)"


def main(ckpt, n="64", *overrides):
    env, ppo, drop_height = build(ckpt, int(n), list(overrides))
    names = [o for _, o in env.subgoals.pairs]
    series, ended = trace(env, ppo)
    t_limit = float(env.seg_timeout[2])
    clip = env.cfg.residual_clip or float("inf")
    print(f"checkpoint {ckpt}; {n} worlds; align threshold delta_goal {env.thresholds()['delta_goal'] * 100:.1f} cm; "
          f"align time limit {t_limit:.2f} s; drop height {drop_height * 100:.0f} cm; "
          f"table top z {env.subgoals.table_top:.3f} m, align goal heights above it (lowest keypoint, cm) "
          + ", ".join(f"{o} {float(env.subgoals.goal_height[2, p]) * 100:.1f}" for p, o in enumerate(names)))
    print("world | outcome | s in align | " + " | ".join(f"{o} d_goal start/min/end (cm) | {o} height end (cm) | "
                                                       f"{o} slip (cm) | {o}'s palm - prior's at the end, xyz (cm)" for o in names))
    rows, dump = [], {}
    for w in range(env.n):
        s = series[w]
        if not s:
            continue
        e = ended.get(w, {"next_seg": 2, "height": s[-1][1]})
        oc = outcome(e, s, drop_height, names, t_limit, env.dt)
        d = torch.tensor([x[0] for x in s]) * 100
        h = torch.tensor([x[1] for x in s]) * 100
        g = torch.tensor([x[2] for x in s]) * 100
        off = torch.tensor([x[3] for x in s]) * 100  # [T, P, 3] palm minus the prior's palm
        arm = torch.tensor([x[4] for x in s])  # [T, P, 7] arm residual
        cells = [f"{d[0, p]:.1f} / {d[:, p].min():.1f} / {d[-1, p]:.1f} | {h[-1, p]:.1f} | {g[-1, p] - g[0, p]:+.1f} | "
                 + " ".join(f"{v:+.1f}" for v in off[-1, p].tolist()) for p in range(len(names))]
        print(f"{w} | {oc} | {len(s) * env.dt:.2f} | " + " | ".join(cells))
        rows.append((oc, d, h, g, off, arm))
        dump[w] = {"outcome": oc, **{k: v.round(decimals=1).tolist() for k, v in (
            ("d_goal_cm", d), ("height_cm", h), ("palm_to_object_cm", g), ("palm_minus_prior_cm", off))},
                   "arm_residual_rad": arm.round(decimals=3).tolist()}
    print(f"\n{len(rows)} of {env.n} worlds started align")
    for oc in sorted({r[0] for r in rows}):
        sel = [r for r in rows if r[0] == oc]
        mins = torch.stack([r[1].min(0).values for r in sel])
        slip = torch.stack([r[3][-1] - r[3][0] for r in sel])
        dz = torch.stack([r[4][-1, :, 2] for r in sel])  # palm height minus the prior's at the end
        # share of each arm's joints whose residual sits at the clip over the segment's last half
        sat = torch.stack([(r[5][len(r[5]) // 2:].abs() >= clip - 1e-3).float().mean((0, 2)) for r in sel])
        dur = sum(len(r[1]) for r in sel) / len(sel) * env.dt
        print(f"{oc}: {len(sel)} worlds, {dur:.2f} s in align on average; min d_goal (cm) median "
              + ", ".join(f"{o} {mins[:, p].median():.1f}" for p, o in enumerate(names))
              + "; slip (cm) median " + ", ".join(f"{o} {slip[:, p].median():+.1f}" for p, o in enumerate(names))
              + "; palm above the prior's at the end (cm) median " + ", ".join(f"{o}'s {dz[:, p].median():+.1f}"
                                                                             for p, o in enumerate(names))
              + "; arm residual joints at the clip (last half) median " + ", ".join(
                  f"{o}'s arm {100 * sat[:, p].median():.0f} %" for p, o in enumerate(names)))
    if os.environ.get("TRACE_JSON"):  # gzip-compressed where the name ends in .gz
        path = os.environ["TRACE_JSON"]
        with (gzip.open if path.endswith(".gz") else open)(path, "wt") as f:
            json.dump({"checkpoint": ckpt, "objects": names, "dt": env.dt, "worlds": dump}, f)


if __name__ == "__main__":
    main(*sys.argv[1:])
