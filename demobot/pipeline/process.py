"""Stage ``process``: demo folder -> processed-demo artifact and report (report sec. 3.1, algorithm 1).

hands (estimator) -> alignment (eq. 1) -> objects (estimator, with the aligned hands masked out) ->
pose refinement (f_task) -> retargeting per robot hand (eq. 2) -> arm IK per robot -> full-body
q_t -> keyframe segments. Wherever the demo has ground truth, every stage's error is measured.
"""
from __future__ import annotations

import inspect
import time
from contextlib import contextmanager
from dataclasses import dataclass, field

import mujoco
import numpy as np
import torch
from scipy.spatial.transform import Rotation

from demobot.hands.alignment import align_hands, depths_at_joints
from demobot.hands.mano import build_mano_layer
from demobot.objects import make_object
from demobot.objects.refine_peg_hole import axis_error
from demobot.objects.track import ObjectTrack
from demobot.pipeline.grasp_report import grasp_report, held_frames
from demobot.retarget.arm_dls import IKRobot
from demobot.retarget.collision import collision_report


@dataclass
class Timer:
    times: dict = field(default_factory=dict)

    @contextmanager
    def stage(self, name):
        t0 = time.perf_counter()
        yield
        self.times[name] = self.times.get(name, 0.0) + time.perf_counter() - t0


def _add_s(poses_a, poses_b, pts) -> np.ndarray:
    """ADD-S (m) per frame: mean distance from each model point under pose a to the closest under pose b."""
    from scipy.spatial import cKDTree

    out = []
    for A, B in zip(poses_a, poses_b):
        pa, pb = pts @ A[:3, :3].T + A[:3, 3], pts @ B[:3, :3].T + B[:3, 3]
        out.append(cKDTree(pb).query(pa)[0].mean())
    return np.array(out)


def _pose_errors(est, gt, pts, symmetric: bool) -> dict:
    """Position, rotation (about any axis; for an axis-symmetric object only its axis counts) and ADD-S."""
    pos = np.linalg.norm(est[:, :3, 3] - gt[:, :3, 3], axis=1)
    if symmetric:
        rot = np.arccos(np.clip((est[:, :3, 2] * gt[:, :3, 2]).sum(1), -1, 1))
    else:
        rot = np.array([Rotation.from_matrix(a[:3, :3].T @ b[:3, :3]).magnitude() for a, b in zip(est, gt)])
    return {"pos_mm": float(pos.mean() * 1e3), "rot_deg": float(np.degrees(rot).mean()),
            "add_s_mm": float(_add_s(est, gt, pts).mean() * 1e3)}


def _solve_arms(arm_ik, scene, robots, base_poses, q) -> list:
    """Every robot's arm motion: jointly through ``solve_scene`` where the plug-in has it, else one by one."""
    q_init = [scene.info.robot(r.name).home[:scene.info.robot(r.name).n_arm] for r in robots]
    if callable(getattr(arm_ik, "solve_scene", None)):
        return arm_ik.solve_scene(scene, robots, base_poses, q, q_init=q_init)
    return [arm_ik.solve(r, P, q_init=q0) for r, P, q0 in zip(robots, base_poses, q_init)]


def _arm_report(am, home) -> dict:
    """IK residuals, and what makes the motion trackable: its start relative to home, its largest step.

    Frames whose pose the solver gave up for clearance or for its per-frame step limit (``tradeoff``)
    are not counted as unreachable: ``ik_pos_err_mm_max`` says what keeping the arms clear cost.
    """
    tradeoff = am.tradeoff if am.tradeoff is not None else np.zeros(len(am.q), bool)
    ok = am.reachable
    return {
        "ik_pos_err_mm_reachable": float(am.pos_err[ok].mean() * 1e3) if ok.any() else None,
        "ik_rot_err_deg_reachable": float(np.degrees(am.rot_err[ok]).mean()) if ok.any() else None,
        "ik_unreachable_frames": int((~ok & ~tradeoff).sum()),
        "ik_tradeoff_frames": int(tradeoff.sum()),
        "ik_pos_err_mm_max": round(float(am.pos_err.max() * 1e3), 2),
        "max_joint_step_rad": round(float(np.abs(np.diff(am.q, axis=0)).max()), 3) if len(am.q) > 1 else 0.0,
        "q0_distance_from_home_rad": round(float(np.linalg.norm(am.q[0] - home)), 3)}


def process_demo(demo, task, scene, plugins: dict, cfg_align: dict, cfg_mano: dict, progress: bool = True):
    """Run the pipeline. ``plugins``: built hand_estimator, object_estimator, pose_refiner, retargeter,
    arm_ik, segmenter. Returns (meta, arrays, report)."""
    timer, report = Timer(), {"task": task.task_name, "demo": str(demo.root), "num_frames": demo.num_frames}
    gt = demo.ground_truth()
    K, T_wc = demo.camera.K, demo.camera.T_world_cam
    sides = sorted({r.hand.replace("allegro_", "") for r in task.robots})
    layers = {s: build_mano_layer(s, **cfg_mano) for s in sides}
    report["hand_layer"] = {s: layers[s].kind for s in sides}

    with timer.stage("hand_estimation"):
        tracks = plugins["hand_estimator"].estimate(demo)
    missing = [s for s in sides if s not in tracks]
    if missing:
        raise ValueError(f"hand estimator found no {missing} hand in {demo.root}")
    aligned, joints = {}, {}
    f64 = dict(dtype=torch.float64)
    with timer.stage("alignment"):  # the depth at the joints of all hands, each frame read once; the hands in parallel
        depths = (dict(zip(sides, depths_at_joints(demo, [tracks[s] for s in sides])))
                  if cfg_align.get("w_depth", 0) > 0 else dict.fromkeys(sides))
        results = align_hands({s: tracks[s] for s in sides}, layers, K, T_wc, depths, **cfg_align)
    for s in sides:
        tr, res = tracks[s], results[s]
        aligned[s], joints[s] = res, res.joints3d
        entry = {"frames_without_hand": int((~tr.valid).sum()), "interpolated": int(res.interpolated.sum()),
                 "reprojection_px": res.reprojection_px}
        if gt is not None:
            with torch.no_grad():
                X = layers[s](*(torch.as_tensor(getattr(tr, k), **f64) for k in ("theta", "beta", "R", "t"))).numpy()
            before = np.linalg.norm(X @ T_wc[:3, :3].T + T_wc[:3, 3] - gt[f"{s}_joints3d"], axis=-1)
            after = np.linalg.norm(res.joints3d - gt[f"{s}_joints3d"], axis=-1)
            entry.update(joint_err_before_mm=float(before[tr.valid].mean() * 1e3),
                         joint_err_after_mm=float(after[tr.valid].mean() * 1e3),
                         joint_err_after_interpolated_mm=float(after[~tr.valid].mean() * 1e3) if (~tr.valid).any() else None)
        report.setdefault("hands", {})[s] = entry

    init = {}
    for o in task.objects:
        a = make_object(o.name, o.shape, **o.params)
        T = np.eye(4)
        T[:3, :3] = Rotation.from_euler("z", o.yaw).as_matrix()
        T[:3, 3] = [o.pos[0], o.pos[1], task.table_height - a.bottom]
        init[o.name] = T
    context = {"init_poses": init, "table_top": task.table_height, "hand_joints": np.stack([joints[s] for s in sides], 1)}
    with timer.stage("object_estimation"):
        cam_tracks = plugins["object_estimator"].estimate(demo, context)
    report["object_estimator"] = getattr(plugins["object_estimator"], "report", {})  # masks used, frames lost
    world = {n: ObjectTrack(T_wc @ t.poses, t.valid, "world") for n, t in cam_tracks.items()}
    with timer.stage("pose_refinement"):
        refined = plugins["pose_refiner"].refine(world, task, demo.keyframes)
    report["objects"] = {n: {"frames_lost": int((~t.valid).sum())} for n, t in world.items()}
    if gt is not None:
        for n in world:
            o = next(p for p in task.objects if p.name == n)
            asset = make_object(n, o.shape, **o.params)
            pts = np.asarray(asset.visual.sample(500, seed=0))
            for name, tr in (("before_refinement", world), ("after_refinement", refined)):
                report["objects"][n][name] = _pose_errors(tr[n].poses, gt[f"object_{n}"], pts, asset.axis_symmetric)
    asm = task.assembly
    if asm and asm.get("from") in [k.label for k in demo.keyframes]:
        labels = [k.label for k in demo.keyframes]
        i = labels.index(asm["from"])
        start = demo.keyframes[i - 1].frame + 1 if i > 0 else 0
        axes = {n: make_object(n, o.shape, **o.params).axis for n, o in ((p.name, p) for p in task.objects)}
        for name, tr in (("before_refinement", world), ("after_refinement", refined)):
            ang, off = axis_error(tr[asm["peg"]].poses[start:], tr[asm["hole"]].poses[start:], axes[asm["peg"]],
                                  axes[asm["hole"]])
            report.setdefault("peg_hole_axis", {})[name] = {"angle_deg": float(np.degrees(ang).mean()),
                                                            "offset_mm": float(off.mean() * 1e3)}

    # retarget every robot, then the arm IK for all of them at once where the plug-in can (it keeps the
    # arms clear of the table and of each other), then one full-body trajectory in actuator order
    m, d = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_kinematics(m, d)
    q = np.tile(scene.info.home_qpos[scene.info.actuator_qpos_adr], (demo.num_frames, 1))
    hands, ik_robots = [], []
    for r in scene.info.robots:
        with timer.stage("retargeting"):
            hm = _retarget(plugins["retargeter"], joints[r.hand.replace("allegro_", "")], r, task, refined)
        names = {n: k for k, n in enumerate(hm.joint_names)}
        for k in range(r.n_arm, len(r.joint_names)):  # scene names are "<robot>/<urdf joint>"
            q[:, int(r.actuator_ids[k])] = hm.q[:, names[r.joint_names[k].split("/", 1)[1]]]
        T_base = np.eye(4)
        T_base[:3, :3] = Rotation.from_quat(d.xquat[r.base_body][[1, 2, 3, 0]]).as_matrix()
        T_base[:3, 3] = d.xpos[r.base_body]
        hands.append(hm)
        ik_robots.append(IKRobot(r.arm, r.hand, T_base, name=r.name))
    with timer.stage("arm_ik"):
        motions = _solve_arms(plugins["arm_ik"], scene, ik_robots, [hm.base for hm in hands], q)
    reachable = np.ones(demo.num_frames, bool)
    for r, am in zip(scene.info.robots, motions):
        q[:, r.actuator_ids[:r.n_arm]] = am.q
        reachable &= am.reachable
    collisions = collision_report(scene, q)
    for r, hm, am in zip(scene.info.robots, hands, motions):
        report.setdefault("robots", {})[r.name] = {
            "retarget_tip_err_mm": (hm.tip_err.mean(0) * 1e3).round(2).tolist(), "scale": hm.scale,
            **_arm_report(am, r.home[:r.n_arm]), **collisions[r.name]}
    with timer.stage("segmentation"):
        segments = plugins["segmenter"].segment(q, {n: t.poses for n, t in refined.items()},
                                                [(k.frame, k.label) for k in demo.keyframes])
    held = held_frames(task, [(s.start, s.end) for s in segments], demo.num_frames)
    report["grasp"] = grasp_report(scene, q, {n: t.poses for n, t in refined.items()}, task.hands, held)
    arrays = {"q": q, "reachable": reachable, **{f"object_{n}": t.poses for n, t in refined.items()},
              **{f"hand_joints_{s}": joints[s] for s in sides}}
    for r, hm in zip(scene.info.robots, hands):  # the retargeted hand as solved (for the report's figure)
        arrays.update({f"hand_q_{r.name}": hm.q, f"hand_base_{r.name}": hm.base, f"hand_tip_err_{r.name}": hm.tip_err})
    kp = {o.name: make_object(o.name, o.shape, **o.params).keypoints for o in task.objects}
    seg_meta = []
    for i, s in enumerate(segments):
        spec = task.segments[i] if i < len(task.segments) else None
        for n, T in s.goal.items():
            arrays[f"goal_{i}_{n}"] = kp[n] @ T[:3, :3].T + T[:3, 3]
        seg_meta.append({"label": s.label, "start": s.start, "end": s.end,
                         "stage": spec.stage if spec else None, "objects": spec.objects if spec else None})
    report["segments"] = seg_meta
    report["time_s"] = {k: round(v, 3) for k, v in timer.times.items()}
    report["time_s"]["total"] = round(sum(timer.times.values()), 3)
    meta = {"task": task.task_name, "fps": demo.fps, "joint_names": scene.info.actuator_joint_names(),
            "segments": seg_meta}
    return meta, arrays, report


def _retarget(retargeter, joints3d, robot, task, objects):
    """One hand; the objects it holds go along where the plug-in takes them (its contacts stay on them)."""
    if "objects" not in inspect.signature(retargeter.retarget).parameters:
        return retargeter.retarget(joints3d, robot.hand)
    held = {o.name: (make_object(o.name, o.shape, **o.params).visual, objects[o.name].poses)
            for o in task.objects if task.hands.get(o.name) == robot.name and o.name in objects}
    return retargeter.retarget(joints3d, robot.hand, objects=held, floor=task.table_height)
