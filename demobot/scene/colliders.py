"""Primitive collision shapes fitted to link meshes.

Mesh-mesh contacts are slow and unstable on the GPU (mujoco_warp#505, #699), so every robot link
collides through one capsule (or, for palms, one box) fitted to its mesh, in the link frame. The
task objects use the same Primitive type for their boxes and cylinders (demobot.objects.shapes).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation


@dataclass(frozen=True)
class Primitive:
    kind: str  # "capsule" | "box" | "sphere" | "cylinder"
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]  # wxyz, rotates the primitive's z axis onto its long axis
    # MuJoCo geom size: capsule and cylinder (radius, half-length), box half extents, sphere (r,)
    size: tuple[float, ...]


@cache
def _load(path: str, scale: tuple[float, float, float]) -> np.ndarray:
    mesh = trimesh.load(path, force="mesh")
    return np.asarray(mesh.vertices, dtype=float) * np.asarray(scale)


def link_vertices(path: str, scale, pos, quat_wxyz) -> np.ndarray:
    """Mesh vertices expressed in the link frame (the geom's pose applied)."""
    v = _load(path, tuple(float(s) for s in scale))
    w, x, y, z = quat_wxyz
    return Rotation.from_quat([x, y, z, w]).apply(v) + np.asarray(pos)


def fit_capsule(points: np.ndarray, coverage: float = 0.95) -> Primitive:
    """Capsule along the points' principal axis holding ``coverage`` of them inside its radius.

    A full-coverage radius would be set by a few flange or cable-port vertices and make the whole
    link fat; the 95th percentile keeps the shape close to the link's body.
    """
    centre = points.mean(axis=0)
    _, _, vt = np.linalg.svd(points - centre, full_matrices=False)
    axis = vt[0]
    t = (points - centre) @ axis
    radial = np.linalg.norm((points - centre) - np.outer(t, axis), axis=1)
    radius = float(np.quantile(radial, coverage))
    lo, hi = float(t.min()) + radius, float(t.max()) - radius
    if hi <= lo:  # shorter than it is wide: a sphere
        mid = centre + axis * (t.min() + t.max()) / 2
        r = float(max(radius, (t.max() - t.min()) / 2))
        return Primitive("sphere", tuple(mid), (1.0, 0.0, 0.0, 0.0), (r,))
    mid = centre + axis * (lo + hi) / 2
    return Primitive("capsule", tuple(mid), _z_to(axis), (radius, (hi - lo) / 2))


def fit_box(points: np.ndarray) -> Primitive:
    """The minimum-volume oriented bounding box of the points."""
    obb = trimesh.bounds.oriented_bounds(points)
    to_origin, extents = obb
    T = np.linalg.inv(to_origin)
    q = Rotation.from_matrix(T[:3, :3]).as_quat()  # xyzw
    return Primitive("box", tuple(T[:3, 3]), (q[3], q[0], q[1], q[2]), tuple(np.asarray(extents) / 2))


def _z_to(axis: np.ndarray) -> tuple[float, float, float, float]:
    axis = axis / np.linalg.norm(axis)
    z = np.array([0.0, 0.0, 1.0])
    if axis @ z < 0:
        axis = -axis
    v = np.cross(z, axis)
    s, c = np.linalg.norm(v), float(z @ axis)
    if s < 1e-12:
        return (1.0, 0.0, 0.0, 0.0)
    q = Rotation.from_rotvec(v / s * np.arctan2(s, c)).as_quat()
    return (q[3], q[0], q[1], q[2])
