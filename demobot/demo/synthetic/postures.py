"""Hand postures of the synthetic person: an open hand, and a grasp closing by one scalar.

Axis-angle per MANO joint in the joint's rest frame (hand frame of demobot.hands.skeleton): fingers
flex about +y (the tip goes to the palm, -z); the thumb opposes about x and flexes about the axis in
the palm plane perpendicular to it. The left hand is the mirror image, so its axis-angles have x and
z negated.
"""
from __future__ import annotations

import numpy as np

from demobot.hands import skeleton

# flexion (rad) at full closure for MCP, PIP, DIP of the four fingers
_FINGER_FLEX = np.array([1.1, 1.3, 0.8])
_THUMB_OPPOSE = 0.9
_THUMB_FLEX = np.array([0.2, 0.5, 0.6])
_THUMB_AXIS = np.array([-np.sin(np.radians(40)), np.cos(np.radians(40)), 0.0])


def grasp_pose(closure: float, side: str) -> np.ndarray:
    """theta [45] of a power grasp closed by ``closure`` in [0, 1] (0 = flat open hand)."""
    c = float(np.clip(closure, 0.0, 1.0))
    theta = np.zeros((16, 3))
    for finger, joints in skeleton.FINGERS.items():
        if finger == "thumb":
            a, b, cc = joints
            theta[a] = np.array([-_THUMB_OPPOSE * c, 0, 0]) + _THUMB_AXIS * _THUMB_FLEX[0] * c
            theta[b] = _THUMB_AXIS * _THUMB_FLEX[1] * c
            theta[cc] = _THUMB_AXIS * _THUMB_FLEX[2] * c
        else:
            for j, flex in zip(joints, _FINGER_FLEX):
                theta[j] = [0, flex * c, 0]
    if side == "left":
        theta[:, [0, 2]] *= -1
    return theta[1:].reshape(45)
