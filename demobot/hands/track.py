"""Per-frame MANO parameters of one hand, as hand estimators return them and alignment refines them."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class HandTrack:
    """One hand over T frames, in the camera frame (OpenCV axes) unless ``frame == 'world'``.

    ``K_hat`` is the estimator's own intrinsics, under which its 3D hand projects onto ``joints2d``.
    """

    side: str
    theta: np.ndarray  # [T,45] axis-angle per joint
    beta: np.ndarray  # [T,10]
    R: np.ndarray  # [T,3,3] global orientation
    t: np.ndarray  # [T,3]
    K_hat: np.ndarray  # [T,3,3]
    joints2d: np.ndarray  # [T,21,2] detected 2D joints, OpenPose order (pixels)
    valid: np.ndarray  # [T] bool: the estimator found this hand in the frame
    conf: np.ndarray | None = None  # [T,21] per-joint confidence of joints2d
    frame: str = "camera"
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        T = len(self.valid)
        shapes = {"theta": (T, 45), "beta": (T, 10), "R": (T, 3, 3), "t": (T, 3), "K_hat": (T, 3, 3),
                  "joints2d": (T, 21, 2)}
        for name, shape in shapes.items():
            a = np.asarray(getattr(self, name), dtype=float)
            if a.shape != shape:
                raise ValueError(f"HandTrack({self.side}).{name}: expected {shape}, got {a.shape}")
            setattr(self, name, a)
        self.valid = np.asarray(self.valid, dtype=bool)
        self.conf = np.ones((T, 21)) if self.conf is None else np.asarray(self.conf, dtype=float)

    def __len__(self) -> int:
        return len(self.valid)
