"""Per-frame object poses, as object estimators and pose refiners exchange them."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class ObjectTrack:
    poses: np.ndarray  # [T,4,4] object in the camera (estimators) or world (refiners) frame, metres
    valid: np.ndarray  # [T] bool: the pose was measured (False: lost, occluded, interpolated)
    frame: str = "camera"  # "camera" | "world"

    def __post_init__(self):
        self.poses = np.asarray(self.poses, dtype=float)
        self.valid = np.asarray(self.valid, dtype=bool)
        if self.poses.ndim != 3 or self.poses.shape[1:] != (4, 4):
            raise ValueError(f"ObjectTrack.poses must be [T,4,4], got {self.poses.shape}")
        if self.valid.shape != self.poses.shape[:1]:
            raise ValueError(f"ObjectTrack.valid must be [T]={self.poses.shape[:1]}, got {self.valid.shape}")
