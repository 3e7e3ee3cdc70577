"""Contact-preserving fingertip targets: where the person's fingertip touches an object, the robot's should too.

The retargeter scales the human hand about its wrist to Allegro's size (its fingers are longer and twice
as far apart), which is right in free space but moves every fingertip that rests on an object off it:
measured on the sync demo's prior, the thumb ended 9 cm from the base and 6 cm from the peg while the
person held them (``grasp_report`` in the process report), so the simulated hand could not hold either.
Near an object the target is therefore the object's surface point nearest the human fingertip, pushed
out along the surface normal by ``offset`` (the robot fingertip's sphere radius minus a small squeeze,
so position control presses the pads on), blended with the scaled target by how close the human tip is:
weight 1 within ``near`` of the surface, 0 beyond ``far``.
"""
from __future__ import annotations

import numpy as np
import trimesh
from scipy.spatial import cKDTree


def tip_anchors(tips: np.ndarray, objects: dict, near: float = 0.015, far: float = 0.035,
                offset: float = 0.010, floor: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(weights [T, F] in [0, 1], anchor points [T, F, 3] world) for human fingertips ``tips`` [T, F, 3].

    ``objects``: name -> (trimesh.Trimesh in the object frame, poses [T, 4, 4] object -> world). Each tip
    anchors to its nearest object. ``floor``: the table top's height; anchors are kept ``offset`` above it
    (a fingertip by the bottom edge of an object on the table is nearest its bottom face, whose anchor
    would lie under the table).
    """
    if not 0 <= near < far:
        raise ValueError(f"contact anchors: need 0 <= near < far, got near={near}, far={far}")
    T, F, _ = tips.shape
    best = np.full((T, F), np.inf)
    anchor = np.zeros((T, F, 3))
    for mesh, poses in objects.values():
        if not isinstance(mesh, trimesh.Trimesh):
            raise TypeError(f"contact anchors: expected a trimesh.Trimesh, got {type(mesh).__name__}")
        R, p = poses[:, None, :3, :3], poses[:, None, :3, 3]  # [T,1,3,3], [T,1,3]
        local = np.einsum("tfji,tfj->tfi", R, tips - p)  # R^T (x - p): tips in the object frame
        surface, normals = _surface(mesh)
        dist, nearest = cKDTree(surface).query(local.reshape(-1, 3))
        point = (surface[nearest] + offset * normals[nearest]).reshape(T, F, 3)
        world = np.einsum("tfij,tfj->tfi", R, point) + p
        dist = dist.reshape(T, F)
        take = dist < best
        best = np.where(take, dist, best)
        anchor = np.where(take[..., None], world, anchor)
    if floor is not None:
        anchor[..., 2] = np.maximum(anchor[..., 2], floor + offset)
    weight = np.clip((far - best) / (far - near), 0.0, 1.0)
    return weight, anchor


def _surface(mesh: trimesh.Trimesh, spacing: float = 0.001) -> tuple[np.ndarray, np.ndarray]:
    """Points about ``spacing`` apart on the surface and their face normals (trimesh's exact closest-point
    query needs rtree, which the project does not depend on; 1 mm is below the retargeting error)."""
    n = int(np.clip(mesh.area / spacing ** 2, 2_000, 200_000))
    pts, faces = trimesh.sample.sample_surface(mesh, n, seed=0)
    return np.asarray(pts), mesh.face_normals[faces]
