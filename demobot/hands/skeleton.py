"""The open hand skeleton: MANO's 16-joint tree with bone lengths from published adult hand data.

Used when no MANO model file is configured (the MANO files cannot be shipped). Same joint order,
parents and 45-dim axis-angle pose as MANO; the shape vector is reinterpreted: beta[0] scales the
whole hand by 1 + 0.1 beta[0], beta[1] the fingers relative to the palm by 1 + 0.05 beta[1], the rest
are unused. Segment lengths are Buchholz, Armstrong & Goldstein (1992), "Anthropometric data for
describing the kinematics of the human hand", as fractions of hand length (0.19 m for an adult).

Hand frame of the right hand at rest: origin at the wrist, x along the extended fingers, y towards
the thumb side, z out of the back of the hand. The left hand is the mirror image (y -> -y).
"""
from __future__ import annotations

import numpy as np

HAND_LENGTH = 0.19  # m
# MANO joint order: wrist, index(3), middle(3), little(3), ring(3), thumb(3)
PARENTS = np.array([-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14])
FINGERS = {"index": (1, 2, 3), "middle": (4, 5, 6), "little": (7, 8, 9), "ring": (10, 11, 12), "thumb": (13, 14, 15)}
# Buchholz 1992 segment lengths / hand length: (metacarpal, proximal, middle, distal); thumb has no middle
_SEGMENTS = {"index": (0.374, 0.265, 0.143, 0.097), "middle": (0.373, 0.277, 0.170, 0.108),
             "ring": (0.336, 0.259, 0.165, 0.107), "little": (0.295, 0.206, 0.117, 0.093),
             "thumb": (0.251, 0.196, 0.158)}
_MCP_Y = {"index": 0.025, "middle": 0.005, "ring": -0.015, "little": -0.033}  # m across the palm
_THUMB_CMC = np.array([0.020, 0.022, -0.012])
_THUMB_DIR = np.array([np.cos(np.radians(40)), np.sin(np.radians(40)), 0.0])
# OpenPose / MediaPipe order of the 21 keypoints as (source, index): joints 0..15 and tips 16..20
# (tips in MANO's vertex order thumb, index, middle, ring, little).
OPENPOSE_FROM_MANO = np.array([0, 13, 14, 15, 16, 1, 2, 3, 17, 4, 5, 6, 18, 10, 11, 12, 19, 7, 8, 9, 20])
TIP_PARENT = np.array([15, 3, 6, 12, 9])  # last joint of thumb, index, middle, ring, little


def rest_skeleton(beta: np.ndarray | None = None, side: str = "right") -> tuple[np.ndarray, np.ndarray]:
    """Rest joints [16,3] and tips [5,3] (thumb, index, middle, ring, little) in the hand frame."""
    beta = np.zeros(10) if beta is None else np.asarray(beta, dtype=float)
    hl = HAND_LENGTH * (1 + 0.1 * beta[0])
    fs = 1 + 0.05 * beta[1]
    J = np.zeros((16, 3))
    tips = np.zeros((5, 3))
    tip_row = {"thumb": 0, "index": 1, "middle": 2, "ring": 3, "little": 4}
    for finger, (a, b, c) in FINGERS.items():
        seg = _SEGMENTS[finger]
        if finger == "thumb":
            J[a] = _THUMB_CMC * hl / HAND_LENGTH
            J[b] = J[a] + _THUMB_DIR * seg[0] * hl
            J[c] = J[b] + _THUMB_DIR * seg[1] * hl * fs
            tips[tip_row[finger]] = J[c] + _THUMB_DIR * seg[2] * hl * fs
            continue
        y = _MCP_Y[finger] * hl / HAND_LENGTH
        L = seg[0] * hl
        J[a] = [np.sqrt(max(L ** 2 - y ** 2, 1e-6)), y, 0.0]
        J[b] = J[a] + [seg[1] * hl * fs, 0, 0]
        J[c] = J[b] + [seg[2] * hl * fs, 0, 0]
        tips[tip_row[finger]] = J[c] + [seg[3] * hl * fs, 0, 0]
    if side == "left":
        J[:, 1] *= -1
        tips[:, 1] *= -1
    elif side != "right":
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")
    return J, tips
