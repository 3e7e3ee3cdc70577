"""The synthetic person's motion: wrist poses, finger postures and object poses per frame.

The task's segments drive it. Per segment, by stage type:
- reach: each acting hand moves to a pre-grasp pose above (or beside) its object, hand open;
- grasp_and_lift: it comes down to the grasp pose (40 % of the segment), closes on the object (by 60 %;
  the object is held from then on) and lifts it;
- goal: held objects move to the segment's goal pose from the task's ``demo.goals`` (absolute, or
  relative to another object's pose at the same keyframe); a segment whose label starts with
  "release" opens the hand, lets go and lifts the hand away instead.
Between key poses every track follows a minimum-jerk profile (rotations by slerp). The keyframe of a
segment is its last frame, except a reach followed by its grasp: with ``reach_keyframe: grasped`` (the
default) the operator marks the reach when the hand has closed on the object (the report's "grasping"
keyframe), so the reach segment holds approach, descent and closure and the pre-grasp curriculum keeps
the robot's hand open until its palm is at the grasp (docs/results/learning_log.md, session 7: closing
on the peg the way the person does, from the pre-grasp pose, knocks it over). ``pre_grasp`` marks it at
the end of the approach instead. A short hold closes the demo.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
import torch
import trimesh
from scipy.spatial.transform import Rotation, Slerp

from demobot.demo.format import Keyframe
from demobot.demo.synthetic.postures import grasp_pose
from demobot.errors import ConfigError
from demobot.hands.mano import OpenSkeleton
from demobot.utils.rotations import pose_matrix

log = logging.getLogger(__name__)


@dataclass
class DemoScript:
    fps: float = 30.0
    durations: dict = field(default_factory=lambda: {"reach": 2.0, "grasp_and_lift": 2.5, "goal": 2.0,
                                                     "start": 0.5, "hold": 0.5})
    lift_height: float = 0.10
    approach_clearance: float = 0.06  # pre-grasp: this far back from the grasp pose, along the palm normal
    palm_gap: float = 0.015  # palm surface to object, along the palm normal, when grasping
    hand_start: dict = field(default_factory=dict)  # side -> wrist position, palm down, fingers +x
    grasps: dict = field(default_factory=dict)  # object -> {fingers: [3], palm: [3], point: [3] (object frame)}
    goals: dict = field(default_factory=dict)  # segment label -> object -> {pos, rpy, relative_to}
    reach_keyframe: str = "grasped"  # grasped: where the next grasp has closed; pre_grasp: the approach's end

    def __post_init__(self):
        if self.reach_keyframe not in _REACH_KEYFRAMES:
            raise ConfigError(f"demo.reach_keyframe: {self.reach_keyframe!r} is not one of {_REACH_KEYFRAMES}")


_REACH_KEYFRAMES = ("grasped", "pre_grasp")


_PALM_CENTRE = np.array([0.045, 0.0, -0.013])  # palm surface centre in the hand frame (open skeleton)


def _frame_from(fingers, palm) -> np.ndarray:
    """Hand rotation with x along ``fingers`` and -z (the palm normal) along ``palm``."""
    x = np.asarray(fingers, float)
    x /= np.linalg.norm(x)
    z = -np.asarray(palm, float)
    z -= x * (z @ x)
    if np.linalg.norm(z) < 1e-6:
        raise ConfigError(f"demo.grasps: fingers {fingers} and palm {palm} must not be parallel")
    z /= np.linalg.norm(z)
    return np.stack([x, np.cross(z, x), z], 1)


class _Track:
    """Key values at frame indices, interpolated with minimum jerk (poses: slerp + lerp)."""

    def __init__(self, first):
        self.keys = [(0, first)]

    def add(self, frame: int, value):
        self.keys.append((frame, value))

    def last(self):
        return self.keys[-1][1]

    def sample(self, T: int, is_pose: bool) -> np.ndarray:
        out = []
        keys = self.keys + [(T - 1, self.keys[-1][1])]
        for (f0, v0), (f1, v1) in zip(keys[:-1], keys[1:]):
            if f1 < f0:
                raise ValueError(f"track keys go back in time: frame {f1} after {f0}")
            for f in range(f0, f1):  # a key repeated at the same frame adds no frame
                s = (f - f0) / (f1 - f0)
                s = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
                if is_pose:
                    rots = Rotation.from_matrix(np.stack([v0[:3, :3], v1[:3, :3]]))
                    out.append(pose_matrix(Slerp([0, 1], rots)(s).as_matrix(), (1 - s) * v0[:3, 3] + s * v1[:3, 3]))
                else:
                    out.append((1 - s) * np.asarray(v0) + s * np.asarray(v1))
        out.append(keys[-1][1])  # the last key's own frame
        return np.stack(out[:T])


def _grasp_geometry(layer: OpenSkeleton, side: str, width: float):
    """Closure whose thumb-to-fingers span fits ``width``, and the grasp centre in the hand frame."""
    f64 = dict(dtype=torch.float64)
    eye, zero = torch.eye(3, **f64)[None], torch.zeros(1, 3, **f64)
    best = None
    for c in np.linspace(0.2, 1.0, 33):
        kp = layer(torch.as_tensor(grasp_pose(c, side), **f64)[None], torch.zeros(1, 10, **f64), eye, zero)[0].numpy()
        thumb, fingers = kp[4], kp[[8, 12]].mean(0)
        span = np.linalg.norm(thumb - fingers)
        err = abs(span - (width + 0.018))  # two finger pads of ~9 mm
        if best is None or err < best[0]:
            best = (err, c, (thumb + fingers) / 2)
    return best[1], best[2]


def _check_straddle(name: str, held: np.ndarray, R_oh: np.ndarray, width: float, slack: float = 0.02) -> bool:
    """Warn when the thumb-to-fingers axis of the grasp does not straddle the held part's narrow side.

    The closure's span runs across the palm (the hand frame's y axis, within ~20 deg at the closures
    that fit 3-8 cm), and is fitted to the held part's narrowest horizontal side; when the part is far
    longer along the hand's y axis, thumb and fingers land on its top and ends, not on opposite sides,
    and nothing is pinched (the sync tab with the fingers along x: docs/results/learning_log.md)."""
    y = R_oh[:, 1]
    across = float(np.ptp(held @ y))
    if across > width + slack:
        log.warning("demo.grasps.%s: the thumb-to-fingers axis (object frame %s) crosses the held part over "
                    "%.3f m, its narrow side is %.3f m: thumb and fingers will not oppose; turn the hand about "
                    "its palm normal", name, np.round(y, 2).tolist(), across, width)
        return False
    return True


def _held_pieces(asset, point: np.ndarray, reach: float = 0.06) -> list:
    """The object's pieces that come within ``reach`` of the grasp point: the part in the hand.

    For a compact object that is all of it; for the sync base's tab it is the tab, so the closure fits the
    tab's width and the palm clears the tab, not the block beside it.
    """
    return [p for p in asset.pieces if np.linalg.norm(np.clip(point, p.bounds[0], p.bounds[1]) - point) <= reach]


def _held_vertices(asset, point: np.ndarray, reach: float = 0.06) -> np.ndarray:
    """Vertices of the held pieces (:func:`_held_pieces`); the whole visual shape if none is near."""
    near = _held_pieces(asset, point, reach)
    return np.concatenate([p.vertices for p in near]) if near else asset.visual.vertices


def _pinched_vertices(asset, point: np.ndarray, R_oh: np.ndarray, band: float = 0.01) -> np.ndarray:
    """Vertices of the held pieces that reach the grasp point's level along the palm normal: what thumb and
    fingers close on. The sync base's low bar under its post is held (it is near) but lies below them."""
    n = R_oh[:, 2]
    level = float(point @ n)
    held = _held_pieces(asset, point)
    near = [p for p, d in ((p, p.vertices @ n) for p in held) if d.min() - band <= level <= d.max() + band]
    chosen = near or held  # (as _held_vertices where nothing reaches the grasp's level)
    return np.concatenate([p.vertices for p in chosen]) if chosen else asset.visual.vertices


def _held_surface(asset, point: np.ndarray, reach: float = 0.06, spacing: float = 0.004) -> np.ndarray:
    """Points ~``spacing`` apart on the surface of the held pieces (:func:`_held_pieces`)."""
    pts = [trimesh.sample.sample_surface_even(p, max(64, int(p.area / spacing ** 2)), seed=0)[0]
           for p in _held_pieces(asset, point, reach)]
    return np.concatenate(pts) if pts else asset.visual.vertices


def _under_palm(points: np.ndarray, palm_centre: np.ndarray, R_oh: np.ndarray,
                half: tuple = (0.06, 0.05)) -> np.ndarray:
    """The points within the palm's footprint (``half`` = half its length along the fingers and its width,
    a person's palm and finger bases), seen along the palm normal. The palm must clear these, not the held
    part's far end: with a pitched grasp of the sync tab along the fingers, its end behind the wrist lifted
    the whole hand 3 cm, and the thumb and fingers closed above the tab (docs/results/learning_log.md)."""
    rel = (points - palm_centre) @ R_oh[:, :2]
    return points[(np.abs(rel[:, 0]) <= half[0]) & (np.abs(rel[:, 1]) <= half[1])]


def _palm_lift(surface: np.ndarray, palm_centre: np.ndarray, R_oh: np.ndarray, gap: float) -> float:
    """How far to move the hand along the back of the hand (>= 0) so the palm is ``gap`` clear of the held
    surface points under it (object frame)."""
    under = _under_palm(surface, palm_centre, R_oh)
    if not len(under):
        return 0.0
    back = R_oh[:, 2]
    return max(0.0, float(np.max(under @ back)) + gap - float(palm_centre @ back))


def build_motion(task, assets: dict, script: DemoScript, layers: dict) -> dict:
    """Per-frame motion of both hands and every object; ``assets``: object name -> ObjectAsset."""
    fps = script.fps
    side_of = {r.name: r.hand.replace("allegro_", "") for r in task.robots}
    current = {}  # object pose at the latest key
    for o in task.objects:
        R = Rotation.from_euler("z", o.yaw).as_matrix()
        current[o.name] = pose_matrix(R, [o.pos[0], o.pos[1], task.table_height - assets[o.name].bottom])
    initial = {n: p.copy() for n, p in current.items()}
    hands = {}
    for s in sorted(set(side_of.values())):
        start = script.hand_start.get(s)
        if start is None:
            raise ConfigError(f"task '{task.task_name}': demo.hand_start.{s} is missing")
        hands[s] = {"pose": _Track(pose_matrix(np.eye(3), start)), "closure": _Track(0.0)}
    grasp = {}  # object -> (closure, T_object_hand)
    for o in task.objects:
        if task.hands.get(o.name) is None:
            continue
        g = script.grasps.get(o.name, {})
        side = side_of[task.hands[o.name]]
        a = assets[o.name]
        point = np.asarray(g.get("point", [0, 0, 0.6 * a.visual.bounds[1, 2]]), float)
        held = _held_vertices(a, point)
        width = float(np.ptp(held[:, :2], axis=0).min())
        closure, centre = _grasp_geometry(layers[side], side, width)
        R_oh = _frame_from(g.get("fingers", [1, 0, 0]), g.get("palm", [0, 0, -1]))
        _check_straddle(o.name, _pinched_vertices(a, point, R_oh), R_oh, width)
        t_oh = point - R_oh @ centre
        # keep the palm out of the object: a gap beyond the held part under it, along the back of the hand
        lift = _palm_lift(_held_surface(a, point), t_oh + R_oh @ _PALM_CENTRE, R_oh, script.palm_gap)
        grasp[o.name] = (closure, pose_matrix(R_oh, t_oh + R_oh[:, 2] * lift))
    holds = []  # [object, side, T_hand_object, first frame, last frame]
    open_hold = {}

    def key(s, f, pose=None, closure=None):
        hands[s]["pose"].add(f, hands[s]["pose"].last() if pose is None else pose)
        hands[s]["closure"].add(f, hands[s]["closure"].last() if closure is None else closure)

    frame = int(round(script.durations.get("start", 0.5) * fps))
    keyframes = []
    closed_at = {}  # segment index -> the frame its grasp has closed (grasp_and_lift segments)
    for seg in task.segments:
        dur = int(round(script.durations[seg.stage] * fps))
        end = frame + dur
        acting = {n: side_of[task.hands[n]] for n in seg.objects}
        for s in set(acting.values()):
            key(s, frame)
        if seg.stage == "reach":
            for n, s in acting.items():
                pre = current[n] @ grasp[n][1]
                pre[:3, 3] += pre[:3, 2] * script.approach_clearance  # back off along the back of the hand
                key(s, end, pre, 0.0)
        elif seg.stage == "grasp_and_lift":
            mid, close = frame + int(0.4 * dur), frame + int(0.6 * dur)
            closed_at[len(keyframes)] = close
            for n, s in acting.items():
                closure, T_oh = grasp[n]
                at = current[n] @ T_oh
                key(s, mid, at, 0.0)
                key(s, close, at, closure)
                open_hold[n] = [n, s, np.linalg.inv(T_oh), close]
                up = at.copy()
                up[2, 3] += script.lift_height
                key(s, end, up)
                current[n] = up @ open_hold[n][2]
        elif seg.label.startswith("release"):
            let_go = frame + int(0.4 * dur)
            for n, s in acting.items():
                key(s, let_go, closure=0.0)
                if n in open_hold:
                    holds.append(open_hold.pop(n) + [let_go])
                up = hands[s]["pose"].last().copy()
                up[2, 3] += script.lift_height
                key(s, end, up)
        else:
            goals = script.goals.get(seg.label)
            if goals is None:
                raise ConfigError(f"task '{task.task_name}': demo.goals has no entry for segment '{seg.label}'")
            targets = {}
            for n in sorted(seg.objects, key=lambda n: "relative_to" in goals.get(n, {})):
                gcfg = goals.get(n)
                if gcfg is None:
                    raise ConfigError(f"task '{task.task_name}': demo.goals.{seg.label} has no pose for '{n}'")
                T = pose_matrix(Rotation.from_euler("xyz", gcfg.get("rpy", [0, 0, 0])).as_matrix(), gcfg["pos"])
                ref = gcfg.get("relative_to")
                targets[n] = (targets.get(ref, current.get(ref)) @ T) if ref is not None else T
            for n, s in acting.items():
                if n not in open_hold:
                    raise ConfigError(f"task '{task.task_name}': segment '{seg.label}' moves '{n}', which is not held")
                key(s, end, targets[n] @ np.linalg.inv(open_hold[n][2]))
                current[n] = targets[n]
        keyframes.append(Keyframe(end, seg.label))
        frame = end
    if script.reach_keyframe == "grasped":
        for i, seg in enumerate(task.segments[:-1]):
            if seg.stage == "reach" and i + 1 in closed_at:
                keyframes[i] = Keyframe(closed_at[i + 1], seg.label)
    T = frame + int(round(script.durations.get("hold", 0.5) * fps)) + 1
    holds += [h + [T - 1] for h in open_hold.values()]

    out_hands = {}
    for s, tr in hands.items():
        poses = tr["pose"].sample(T, True)
        closure = tr["closure"].sample(T, False)
        out_hands[s] = {"R": poses[:, :3, :3], "t": poses[:, :3, 3], "closure": closure,
                        "theta": np.stack([grasp_pose(c, s) for c in closure])}
    out_objects = {}
    for n, pose0 in initial.items():
        poses = np.repeat(pose0[None], T, 0)
        for obj, s, T_ho, f0, f1 in sorted((h for h in holds if h[0] == n), key=lambda h: h[3]):
            wrist = np.concatenate([np.concatenate([out_hands[s]["R"], out_hands[s]["t"][..., None]], 2),
                                    np.tile([[[0, 0, 0, 1.0]]], (T, 1, 1))], 1)
            poses[f0:f1 + 1] = wrist[f0:f1 + 1] @ T_ho
            poses[f1 + 1:] = poses[f1]
        out_objects[n] = poses
    return {"fps": fps, "num_frames": T, "hands": out_hands, "objects": out_objects, "keyframes": keyframes}
