"""Geometry of the 21 OpenPose-order hand keypoints shared by the stages that read them."""
from __future__ import annotations

import numpy as np

from demobot.utils.rotations import pose_matrix

# bones (parent, child) of the 21 keypoints
BONES = [(0, 1), (1, 2), (2, 3), (3, 4)] + [(0, b) for b in (5, 9, 13, 17)] + \
    [(b + k, b + k + 1) for b in (5, 9, 13, 17) for k in range(3)]


def palm_axes(kp: np.ndarray) -> np.ndarray:
    """Columns: along the fingers (wrist -> middle knuckle), across the palm (ring -> index knuckle), normal."""
    a = kp[9] - kp[0]
    a = a / np.linalg.norm(a)
    c = kp[5] - kp[13]
    c = c - a * (c @ a)
    c = c / np.linalg.norm(c)
    return np.stack([a, c, np.cross(a, c)], 1)


def palm_frame(kp: np.ndarray) -> np.ndarray:
    """A rigid 4x4 frame on the palm: palm_axes at the wrist."""
    return pose_matrix(palm_axes(kp), kp[0])


def palm_turn_rate(joints3d: np.ndarray, fps: float) -> np.ndarray:
    """[T-1] rad/s: how fast the palm frame (palm_axes) turns from each frame to the next, of [T, 21, 3] keypoints."""
    R = np.stack([palm_axes(kp) for kp in joints3d])
    cos = (np.einsum("tij,tij->t", R[1:], R[:-1]) - 1) / 2  # (trace(R_t^T R_{t-1}) - 1) / 2
    return np.arccos(np.clip(cos, -1, 1)) * fps
