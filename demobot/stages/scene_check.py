"""Stage ``scene``: build the task's scene and every configured plug-in, run them together, report.

All worlds are reset by the configured reset plug-in (objects randomised), then hold the home
posture through the configured actuator for ``scene_check.steps`` control steps, with the curricula
applied to the targets. Each step logs contacts, overflow/NaN flags, joint tracking error and every
configured reward term for each (hand, object) pair of the task's first segment. Since no demo has
been processed at this stage, each object's sub-goal is its own pose after the reset: d_goal then
measures how much the robots and physics disturbed it.
"""
from __future__ import annotations

import csv
import io
import time
from pathlib import Path

import torch
from tqdm import tqdm

from demobot.components import build_components
from demobot.envs.readout import SceneReader
from demobot.envs.rewards import pair_context
from demobot.tasks.spec import STAGE_TYPES
from demobot.utils.io import write_atomic, write_json


def run_scene_check(cfg, run_dir: Path) -> dict:
    sc = cfg.scene_check
    n, steps, decimation = int(sc.num_worlds), int(sc.steps), int(sc.decimation)
    c = build_components(cfg, n)
    sim, info, task = c.sim, c.scene.info, c.task
    dev = sim.device
    all_worlds = torch.ones(n, dtype=torch.bool, device=dev)
    c.reset.reset(sim, all_worlds)
    c.actuator.resample(all_worlds)

    seg = task.segments[0] if task.segments else None
    pairs = [(info.robot(task.hands[o]), info.object(o)) for o in (seg.objects if seg else [])]
    stage = torch.full((n,), STAGE_TYPES.index(seg.stage) if seg else 0, dtype=torch.long, device=dev)
    reader = SceneReader(sim)
    robot_index = {r.name: i for i, r in enumerate(info.robots)}
    goal = {o.name: sim.site_pos(o.keypoint_sites).float().clone() for _, o in pairs}

    qa = torch.as_tensor(info.actuator_qpos_adr, device=dev)
    home = torch.as_tensor(info.home_qpos, dtype=torch.float32, device=dev)[qa].expand(n, -1).clone()
    lo, hi = (torch.as_tensor(info.joint_range[:, k], dtype=torch.float32, device=dev) for k in (0, 1))
    open_pose = torch.zeros_like(home[0]).clamp(lo, hi)
    target = home
    for r, _ in pairs:
        hand_dims = torch.as_tensor(r.actuator_ids[r.n_arm:], device=dev)
        for cur in c.curricula.values():
            target = cur.modify_targets(target, stage, hand_dims, open_pose[hand_dims])
    thresholds = {k: v for cur in c.curricula.values() for k, v in cur.thresholds().items()}

    rows, t0 = [], time.perf_counter()
    for step in tqdm(range(steps), desc=f"scene check ({sim.name}, {n} worlds)", unit="step",
                     disable=steps < 20):
        sim.step(decimation, c.actuator.control(target))
        row = {"step": step, "sim_time": float(sim.get("time").float().mean()),
               "contacts": float(sim.contact_count().float().mean()),
               "overflow": int(sim.overflow().sum()), "nan": int(sim.nan().sum()),
               "tracking_err": float((sim.get("qpos")[:, qa].float() - target).abs().max())}
        rd = reader.read()
        for r, o in pairs:
            height = rd.kp[o.name][..., 2].min(-1).values - info.table_top
            ctx = pair_context(rd, robot_index[r.name], o.name, goal[o.name], height, stage, {}, thresholds)
            total, parts = c.rewards(ctx)
            row[f"reward/{r.name}/{o.name}"] = float(total.mean())
            for name, v in parts.items():
                row[f"reward/{r.name}/{o.name}/{name}"] = float(v.mean())
        rows.append(row)
    if dev.type == "cuda":
        torch.cuda.synchronize()
    wall = time.perf_counter() - t0

    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    write_atomic(run_dir / "scene_check.csv", buf.getvalue())
    summary = {
        "stage": "scene", "task": task.task_name, "sim": sim.name, "device": str(dev), "num_worlds": n,
        "nq": sim.nq, "nv": sim.nv, "nu": sim.nu, "physics_steps": steps * decimation * n,
        "physics_steps_per_s": steps * decimation * n / wall, "wall_s": wall,
        "actuator": cfg.actuator.name, "reset": cfg.reset.name, "reward_terms": list(c.rewards.terms),
        "curricula": list(c.curricula), "final": rows[-1],
        "max_tracking_err_rad": max(r["tracking_err"] for r in rows[steps // 2:]),
        "any_overflow": any(r["overflow"] for r in rows), "any_nan": any(r["nan"] for r in rows),
    }
    write_json(run_dir / "summary.json", summary)
    return summary
