"""What moves sync's objects off their align goal after the mean action's pass-through (gpu_session30's
align_floor.py: closest as the demo's 2-s align segment ends, then 10 mm away within 0.2 s). One world from the
demo's object poses, the checkpoint's mean action, delta_goal 2 mm (the align never completes, so it runs to its
timeout). Every STRIDE control steps of the align, for each object and the hand that carries it:
  - d: the object's distance to its align goal (mean keypoint distance, what delta_goal is compared with);
  - palm moved / slip: since the reference time T0 (default 2.0 s), how far the palm moved (the arm) and how far
    the object's keypoint centroid moved relative to the palm's position (the grip; a turn of the palm about the
    object counts here too), in mm;
  - arm lag: the largest |q - target| over the arm's 7 joints (rad), the PD's tracking error under load;
  - demo speed: |qd_des| of the arm (rad/s), the demo's own joint velocity the feed-forward passes on (zero once
    the demo's segment has ended and its last frame is held).
  - contacts: the normal force (N) on the object from each other body group (its own hand, the other object,
    the other robot, the table), CPU MuJoCo's contacts of the world.
So a grip that lets go (slip grows, palm still), an arm that sags or overshoots (palm moves, the target still) and
a policy that steers away (the target itself moves) are told apart.

    [STRIDE=5 T0=2.0 PROCESSED=.bench/processed_sync] python docs/results/sync_drift_session31/drift.py \
        <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import mujoco
import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "sync_lift_session15"))
from policy_io import load_ppo, set_delta_goal, zero_noise_env  # noqa: E402

ALIGN = 2  # sync: reach, lift, align, pre_insert, insert


def touching(forces: dict, min_n: float = 0.5) -> str:
    """One object's contact_forces as "group:N ..." (groups pressing with at least min_n newtons), "-" when none."""
    return " ".join(f"{g}:{f:.0f}" for g, f in sorted(forces.items()) if f >= min_n) or "-"


def contact_forces(env, world: int = 0) -> dict:
    """object name -> {body group: summed normal force, N}: every contact of the object in ``world``, the other body
    grouped by its name's prefix (a robot's, another object, anything else as the table/world)."""
    m, d, info = env.sim.model, env.sim.datas[world], env.sim.info
    objs = {o.body: o.name for o in info.objects}
    robots = [r.name for r in info.robots]
    out = {n: {} for n in objs.values()}
    c6 = np.zeros(6)
    for i, c in enumerate(d.contact[:d.ncon]):
        b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
        for obj, other in ((b1, b2), (b2, b1)):
            if obj not in objs:
                continue
            name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, other) or "world"
            group = objs.get(other) or next((r for r in robots if name.startswith(f"{r}/")), "table")
            mujoco.mj_contactForce(m, d, i, c6)
            out[objs[obj]][group] = out[objs[obj]].get(group, 0.0) + float(c6[0])
    return out


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    stride, t0 = int(os.environ.get("STRIDE", "5")), float(os.environ.get("T0", "2.0"))
    env = zero_noise_env(1, overrides, os.environ.get("PROCESSED", ".bench/processed_sync"))
    ppo = load_ppo(env, ck)
    set_delta_goal(env, 0.002)
    pairs = env.subgoals.pairs  # (robot index, object)
    robots = env.sim.info.robots
    arm_ids = {r: torch.as_tensor(robots[r].actuator_ids[:robots[r].n_arm]) for r, _ in pairs}
    print(f"{ck}: one world, the mean, delta_goal 2 mm, reference T0 {t0:.2f} s, {' '.join(overrides)}")
    print("  t (s) | " + " | ".join(f"{o} ({robots[r].name}): d / palm moved / slip (mm), arm lag (rad), demo speed (rad/s), contacts (N)"
                                    for r, o in pairs))
    td = env.reset()
    k, ref = 0, None
    for _ in range(int(env.prior.duration / env.dt * 3)):
        a = ppo.act_inference(td["observation"])
        td["action"] = a
        seg = int(env.seg[0])
        target, qd_des = env.targets_and_velocity(a)  # what this step's PD is given
        nxt = env.step(td)["next"]
        if seg != ALIGN:
            if seg > ALIGN or bool(nxt["done"][0]):
                print(f"  the episode ended in segment {seg} before the align")
                return
            td = nxt.clone()
            continue
        t = (k + 1) * env.dt  # the state read below is at the end of this step
        rd = env.reader.read()
        palm = env.subgoals.palms(rd)[0]  # [P, 3]
        cent = {o: rd.kp[o][0].mean(0) for _, o in pairs}
        if ref is None and t >= t0 - 1e-6:
            ref = {o: (palm[p].clone(), (cent[o] - palm[p]).clone()) for p, (_, o) in enumerate(pairs)}
        ended = int(env.seg[0]) != ALIGN or bool(nxt["done"][0])
        if k % stride == stride - 1 or ended:
            cells, forces = [], contact_forces(env)
            for p, (r, o) in enumerate(pairs):
                d = float((rd.kp[o][0] - env.subgoals.prior.goals[o][ALIGN]).norm(dim=-1).mean())
                moved = slip = float("nan")
                if ref is not None:
                    moved = float((palm[p] - ref[o][0]).norm())
                    slip = float((cent[o] - palm[p] - ref[o][1]).norm())
                ids = arm_ids[r]
                lag = float((rd.q[0, ids] - target[0, ids]).abs().max())
                speed = float(qd_des[0, ids].norm()) if qd_des is not None else float("nan")
                touch = touching(forces[o])
                cells.append(f"{1e3 * d:5.1f} / {1e3 * moved:5.1f} / {1e3 * slip:5.1f}, {lag:.3f}, {speed:.2f}, {touch}")
            print(f"  {t:5.2f} | " + " | ".join(cells))
        k += 1
        if ended:
            print(f"  align ended after {t:.2f} s: {'completed' if int(env.seg[0]) > ALIGN else 'episode ended'}")
            return
        td = nxt.clone()


if __name__ == "__main__":
    main()
