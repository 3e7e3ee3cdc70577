"""How well the kinematic prior holds each object: fingertip-to-surface distances while the person holds it.

The retargeted trajectory is kinematic (report sec. 3.2, "modality gap"): nothing makes the robot's
fingertips touch the object the person held. A simulated hand holds an object only with its thumb and
at least one finger on opposite sides of it, so the residual policy has to close whatever gap the prior
leaves. This report measures that gap on the MuJoCo scene's own collision shapes (fingertip spheres
against the object's primitives, ``mj_geomDistance``), per (hand, object) pair of the task, over the
frames where the demo holds the object: its grasp-and-lift segment (the reach keyframe marks the closed
grasp; ``held_frames``'s ``closed_fraction`` for demos annotated otherwise) and every later goal segment
that moves it.
"""
from __future__ import annotations

import mujoco
import numpy as np

from demobot.scene.info import is_collider

THUMB = 3  # SceneInfo.fingertip_bodies order: index, middle, ring, thumb


def held_frames(task, spans, num_frames: int, closed_fraction: float = 1.0) -> dict[str, np.ndarray]:
    """object -> [T] bool: frames where the demo holds it; ``spans`` = each segment's (start, end) frame.

    ``closed_fraction``: the held part of a grasp-and-lift segment, its last fraction: all of it where the
    reach keyframe marks the closed grasp (the synthetic demo's default), 0.4 where it marks the pre-grasp
    pose (``demo.reach_keyframe=pre_grasp``: descent, closure and lift are then all in this segment)."""
    held = {o.name: np.zeros(num_frames, bool) for o in task.objects}
    grasped = set()
    for (start, end), spec in zip(spans, task.segments):
        for name in spec.objects:
            if spec.stage == "grasp_and_lift":
                held[name][end - int(closed_fraction * (end - start)):end + 1] = True
                grasped.add(name)
            elif spec.stage == "goal" and name in grasped:
                held[name][start:end + 1] = True
    return held


def grasp_report(scene, q: np.ndarray, object_poses: dict, hands: dict, held: dict, touch: float = 0.01) -> dict:
    """Per "<robot>/<object>" pair: how the prior's fingertips sit on the object while it is held.

    ``q`` [T, nu] actuator order; ``object_poses`` name -> [T, 4, 4] world; ``hands`` object -> robot name.
    Returns tip_dist_mm (median over held frames, per fingertip index/middle/ring/thumb; negative = inside),
    touching_tips (mean number within ``touch``) and pinch_frames (fraction of held frames with the thumb
    and at least one finger within ``touch``: the least a hand needs to hold an object by friction).
    """
    m, info = scene.model, scene.info
    d = mujoco.MjData(m)
    robots = {r.name: r for r in info.robots}
    objects = {o.name: o for o in info.objects}
    tip_geoms = {n: [_geom_of(m, b) for b in r.fingertip_bodies] for n, r in robots.items()}
    # the objects' colliders only: a visual mesh is one convex hull to mj_geomDistance, which for the sync
    # base's tab fills the corners between the tab and the block
    obj_geoms = {n: [g for g in range(m.ngeom) if m.geom_bodyid[g] == o.body and is_collider(m, g)]
                 for n, o in objects.items()}
    pairs = [(hands[n], n) for n in object_poses if hands.get(n) in robots and held.get(n, np.zeros(0)).any()]
    dist = {p: [] for p in pairs}
    fromto = np.zeros(6)
    frames = sorted(set(np.flatnonzero(np.any([held[o] for _, o in pairs], 0)))) if pairs else []
    for t in frames:
        d.qpos[:] = info.posture_qpos(q[t], {n: T[t] for n, T in object_poses.items()})
        mujoco.mj_kinematics(m, d)
        for rob, obj in pairs:
            if held[obj][t]:
                dist[(rob, obj)].append([min(mujoco.mj_geomDistance(m, d, g, h, 0.5, fromto) for h in obj_geoms[obj])
                                         for g in tip_geoms[rob]])
    out = {}
    for (rob, obj), rows in dist.items():
        D = np.asarray(rows)  # [held frames, 4]
        near = D < touch
        out[f"{rob}/{obj}"] = {
            "held_frames": len(D), "tip_dist_mm": np.round(np.median(D, 0) * 1e3, 1).tolist(),
            "touching_tips": round(float(near.sum(1).mean()), 2),
            "pinch_frames": round(float((near[:, THUMB] & near[:, :THUMB].any(1)).mean()), 3)}
    return out


def _geom_of(m, body: int) -> int:
    geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] == body and is_collider(m, g)]
    if not geoms:
        raise ValueError(f"grasp report: fingertip body {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, body)} "
                         f"has no collision geom")
    return geoms[0]
