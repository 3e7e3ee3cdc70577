"""Why does the prior not do the task? Replay it open loop and measure where it breaks.

    python -m demobot.diagnostics.prior_replay <processed dir> [--squeeze=RAD] [hydra overrides, e.g. +task=sync]

Measurements, each about one link of the chain demo -> prior -> simulation:

- ``palm_off_target_mm``: per 10-frame block, how far each robot's palm (forward kinematics of the
  artifact's q) is from the palm pose the hand retargeting asked for. Non-zero where the arm IK gave
  way, usually to keep the hand out of the table (``arm_ik=dls_collision``'s trade-off frames).
- ``table_penetration_mm``: the deepest the retargeted hand would go into the table if the arm had
  followed it exactly (the hand's colliders at the retargeted palm pose): the reason for the above.
- ``replay``: the prior executed through the actuator on CPU MuJoCo, zero residual, demo indexed by
  global time: the arms' tracking error, each object's highest lift above its start, and the force of
  each hand on the object it holds (``hand_on_object_N``, per 10-frame block: the largest summed normal
  force and the most negative net vertical force; a hand that presses the object down shows < 0), and
  how far each object has been moved (``object_moved_mm``, per 10-frame block: its keypoints' largest
  displacement from their start; non-zero before the demo grasps it = the hand knocked it).
- ``replay_squeeze`` (with ``--squeeze=RAD``): the same with RAD added to every flexion joint of a hand
  while the demo holds its object: whether a residual inside the clip (0.25 rad) can hold and lift it.
- ``segmented_replay`` (with ``--segments``): one episode as training runs it from s0 (temporal segments,
  the configured curricula, zero residual): when each sub-goal was met, how far each object had moved by
  the end of each segment, and how the episode ended.
"""
from __future__ import annotations

import json
import re
import sys

import mujoco
import numpy as np
import torch

from demobot.pipeline.artifact import load_processed
from demobot.scene.info import is_collider
from demobot.utils.rotations import pose_matrix


def palm_off_target(scene, arrays: dict) -> dict:
    """Robot -> [T] m: palm position (FK of the artifact's q) to the retargeted palm pose."""
    m, info = scene.model, scene.info
    d = mujoco.MjData(m)
    out = {r.name: np.zeros(len(arrays["q"])) for r in info.robots}
    for t, q in enumerate(arrays["q"]):
        d.qpos[:] = info.posture_qpos(q)
        mujoco.mj_kinematics(m, d)
        for r in info.robots:
            out[r.name][t] = np.linalg.norm(d.xpos[r.palm_body] - arrays[f"hand_base_{r.name}"][t, :3, 3])
    return out


def hand_table_penetration(scene, arrays: dict) -> dict:
    """Robot -> [T] m: deepest penetration of the robot's hand colliders into static geoms (the table) with
    the hand placed at its retargeted palm pose and joint angles (the arm left out)."""
    m, info = scene.model, scene.info
    d = mujoco.MjData(m)
    out = {}
    fromto = np.zeros(6)
    static = [g for g in range(m.ngeom) if m.body_weldid[m.geom_bodyid[g]] == 0 and is_collider(m, g)]
    for r in info.robots:
        hand_bodies = _subtree(m, r.palm_body)
        geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] in hand_bodies and is_collider(m, g)]
        depth = np.zeros(len(arrays["q"]))
        for t, q in enumerate(arrays["q"]):
            d.qpos[:] = info.posture_qpos(q)
            mujoco.mj_kinematics(m, d)
            # move the hand rigidly from where the arm put it to where retargeting wanted it
            T_have = pose_matrix(d.xmat[r.palm_body].reshape(3, 3), d.xpos[r.palm_body])
            T_move = arrays[f"hand_base_{r.name}"][t] @ np.linalg.inv(T_have)
            for g in geoms:
                d.geom_xpos[g] = T_move[:3, :3] @ d.geom_xpos[g] + T_move[:3, 3]
                d.geom_xmat[g] = (T_move[:3, :3] @ d.geom_xmat[g].reshape(3, 3)).ravel()
            depth[t] = max(0.0, -min(mujoco.mj_geomDistance(m, d, g, s, 0.1, fromto) for g in geoms for s in static))
        out[r.name] = depth
    return out


def squeeze_residual(env, held: dict, squeeze: float) -> torch.Tensor:
    """[T_frames, nu]: ``squeeze`` rad on the flexion joints of each hand while the demo holds its object."""
    info, task = env.sim.info, env.task
    out = torch.zeros(len(next(iter(held.values()))), env.nu)
    for obj, frames in held.items():
        robot = task.hands.get(obj)
        if robot is None:
            continue
        dims = info.robot(robot).flexion_actuators().tolist()
        out[torch.as_tensor(frames).nonzero().squeeze(1)[:, None], torch.as_tensor(dims)] = squeeze
    return out


def hand_forces(env, world: int = 0) -> dict:
    """"<robot>/<object>" -> (normal, vertical) N: the summed normal force of the robot's contacts with the
    object it holds, and their net vertical force on it (negative: pushing it down), one world of CPU MuJoCo."""
    m, d, info = env.sim.model, env.sim.datas[world], env.sim.info
    robot_of = {o.body: env.task.hands.get(o.name) for o in info.objects if env.task.hands.get(o.name)}
    names = {o.body: o.name for o in info.objects}
    out = {f"{r}/{names[b]}": [0.0, 0.0] for b, r in robot_of.items()}
    c6 = np.zeros(6)
    for i, c in enumerate(d.contact[:d.ncon]):
        b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
        for obj, other, sign in ((b1, b2, -1.0), (b2, b1, 1.0)):  # the force acts from geom1 on geom2
            robot = robot_of.get(obj)
            if robot and mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, other).startswith(f"{robot}/"):
                mujoco.mj_contactForce(m, d, i, c6)
                key = f"{robot}/{names[obj]}"
                out[key][0] += c6[0]
                out[key][1] += sign * float((c.frame.reshape(3, 3).T @ c6[:3])[2])
    return out


def replay(env, residual: torch.Tensor | None = None) -> dict:
    """The prior through ``env``'s actuator and simulator (world 0); the env should index the demo by
    global time (``ablation=no_segment``) with the curricula off, as :func:`main` composes it.
    ``residual`` [T_frames, nu]: added to the prior at each demo frame (zero: the prior alone).
    ``hand_on_object_N``: per 10-frame block of the demo, the largest summed normal force of each hand on
    the object it holds and the most negative net vertical force (a hand that pinches lifts: > 0)."""
    env.reset()
    arm = torch.cat([torch.as_tensor(r.actuator_ids[:r.n_arm]) for r in env.sim.info.robots])
    zero = torch.zeros(1, env.nu)
    kp0 = {o: k[0].clone() for o, k in env.reader.read().kp.items()}
    start = {o: float(kp0[o][:, 2].min()) for o in env.reader.objects}
    lift = dict.fromkeys(start, 0.0)
    err = []
    blocks = -(-int(round(env.prior.duration * env.prior.fps)) // 10) + 1
    force = {k: np.zeros((blocks, 2)) for k in hand_forces(env)}
    moved = {o: np.zeros(blocks) for o in kp0}
    for _ in range(int(env.prior.duration / env.dt)):
        frame = int(float(env.sim.get("time")[0]) * env.prior.fps)
        delta = zero
        if residual is not None:
            delta = residual[min(frame, len(residual) - 1)][None]
        target, qd_des = env.targets_and_velocity(delta)
        env.sim.step(env.cfg.decimation, env.c.actuator.control(target, qd_des))
        rd = env.reader.read()
        err.append(float((rd.q - target).abs()[0, arm].max()))
        b = min(frame // 10, blocks - 1)
        for o in lift:
            lift[o] = max(lift[o], float(rd.kp[o][0, :, 2].min()) - start[o])
            moved[o][b] = max(moved[o][b], float((rd.kp[o][0] - kp0[o]).norm(dim=-1).max()))
        for k, (normal, vertical) in hand_forces(env).items():
            force[k][b] = max(force[k][b, 0], normal), min(force[k][b, 1], vertical)
    err = np.asarray(err)
    return {"arm_tracking_err_rad": {"mean": round(float(err.mean()), 4), "p95": round(float(np.quantile(err, 0.95)), 4),
                                     "max": round(float(err.max()), 4)},
            "object_max_lift_m": {o: round(v, 4) for o, v in lift.items()},
            "hand_on_object_N": {k: {"normal_max": np.round(f[:, 0], 1).tolist(), "vertical_min": np.round(f[:, 1], 1).tolist()}
                                 for k, f in force.items()},
            "object_moved_mm": {o: np.round(1e3 * v).astype(int).tolist() for o, v in moved.items()}}


def segmented_replay(env, max_steps: int = 100_000) -> dict:
    """One zero-residual episode of ``env`` (world 0) from s0, as training runs it, until it ends."""
    names = [seg.label for seg in env.task.segments]
    td = env.reset()
    kp0 = {o: k[0].clone() for o, k in env.reader.read().kp.items()}
    moved = {o: [0.0] * len(names) for o in kp0}
    reached, seg, ended = [], 0, f"still running after {max_steps} steps"
    for step in range(1, max_steps + 1):
        td["action"] = torch.zeros(env.n, env.nu, device=env.device)
        nxt = env.step(td)["next"]  # no reset: the episode's last state stays readable
        rd = env.reader.read()
        for o in kp0:
            moved[o][seg] = max(moved[o][seg], float((rd.kp[o][0] - kp0[o]).norm(dim=-1).max()))
        if int(env.seg[0]) != seg or bool(env.success[0]):
            reached.append(round(step * env.dt, 2))
            seg = int(env.seg[0])
        if bool(nxt["done"][0]):
            ended = "success" if bool(env.success[0]) else ("timeout" if bool(nxt["truncated"][0]) else "terminated")
            break
        td = nxt.clone()
    return {"sub_goals_reached": len(reached), "reached_at_s": dict(zip(names, reached)),
            "ended": f"{ended} in segment '{names[seg]}' at {round(step * env.dt, 2)} s",
            "object_moved_mm_by_segment": {o: dict(zip(names, np.round(1e3 * np.asarray(v)).astype(int).tolist()))
                                           for o, v in moved.items()}}


def diagnose(cfg, processed, squeeze: float = 0.0) -> dict:
    from demobot.envs.build import make_env
    from demobot.pipeline.grasp_report import held_frames

    env = make_env(cfg, 1, processed)  # one scene for the kinematic checks and the replay
    meta, arrays = load_processed(processed, task=env.task.task_name)
    scene = env.c.scene
    blocks = lambda x: np.round(1e3 * np.maximum.reduceat(x, np.arange(0, len(x), 10))).astype(int).tolist()  # noqa: E731
    off, pen = palm_off_target(scene, arrays), hand_table_penetration(scene, arrays)
    out = {"frames": len(arrays["q"]), "segments": [(s["label"], s["start"], s["end"]) for s in meta["segments"]],
            "palm_off_target_mm": {k: blocks(v) for k, v in off.items()},
            "table_penetration_mm": {k: blocks(v) for k, v in pen.items()},
            "replay": replay(env)}
    if squeeze:  # can a residual within the clip hold what the prior only touches?
        held = held_frames(env.task, [(s["start"], s["end"]) for s in meta["segments"]], len(arrays["q"]))
        out["replay_squeeze"] = {"squeeze_rad": squeeze, **replay(env, squeeze_residual(env, held, squeeze))}
    return out


def _subtree(m, root: int) -> set:
    out = {root}
    for b in range(root + 1, m.nbody):
        if m.body_parentid[b] in out:
            out.add(b)
    return out


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if argv else 2)
    from hydra import compose, initialize_config_dir

    from demobot import plugin_loader
    from demobot.app import CONF_DIR

    plugin_loader.load_builtin()
    squeeze = [float(a.split("=", 1)[1]) for a in argv[1:] if a.startswith("--squeeze=")]
    segments = "--segments" in argv[1:]
    overrides = [a for a in argv[1:] if not a.startswith("--squeeze=") and a != "--segments"] or ["+task=sync"]
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0", "curriculum=[]",
                                           "ablation=no_segment", *overrides])
        seg_cfg = compose("config", overrides=["sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0", *overrides])
    report = diagnose(cfg, argv[0], squeeze[-1] if squeeze else 0.0)
    if segments:
        from demobot.envs.build import make_env

        report["segmented_replay"] = segmented_replay(make_env(seg_cfg, 1, argv[0]))
    text = json.dumps(report, indent=1)
    print(re.sub(r"\[\s+([^\[\]{}]*?)\s+\]", lambda mt: "[" + re.sub(r"\s+", " ", mt.group(1)) + "]", text))


if __name__ == "__main__":
    main()
