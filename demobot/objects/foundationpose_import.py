"""``object_estimator=foundationpose_import``: read FoundationPose's per-frame output.

FoundationPose's demo writes ``ob_in_cam/<frame id>.txt``, one 4x4 object-to-camera matrix (metres)
per frame. DemoBot expects one such folder per object: ``<demo>/<root>/<object>/ob_in_cam/000000.txt``.
Frames without a file, or with a matrix that is not a finite rigid transform, are marked invalid
(lost) and reported, never filled silently.
"""
from __future__ import annotations

import numpy as np

from demobot.demo.format import FRAME_NAME, DemoError
from demobot.objects.registry import OBJECT_ESTIMATOR
from demobot.objects.track import ObjectTrack


def read_pose_txt(path) -> np.ndarray | None:
    try:
        T = np.loadtxt(path, dtype=float)
    except (OSError, ValueError):
        return None
    if T.shape != (4, 4) or not np.isfinite(T).all() or not np.allclose(T[3], [0, 0, 0, 1], atol=1e-6):
        return None
    R = T[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-3) or np.linalg.det(R) < 0:
        return None
    return T


@OBJECT_ESTIMATOR.register("foundationpose_import")
class FoundationPoseImport:
    def __init__(self, root: str = "foundationpose"):
        self.root = root

    def estimate(self, demo, context: dict | None = None) -> dict[str, ObjectTrack]:
        tracks = {}
        for name in demo.objects:
            folder = demo.root / self.root / name / "ob_in_cam"
            if not folder.is_dir():
                raise DemoError(f"{folder}: FoundationPose output for object '{name}' not found "
                                f"(object_estimator.root={self.root})")
            poses, valid = np.tile(np.eye(4), (demo.num_frames, 1, 1)), np.zeros(demo.num_frames, bool)
            for i in range(demo.num_frames):
                T = read_pose_txt(folder / FRAME_NAME.format(i).replace(".png", ".txt"))
                if T is not None:
                    poses[i], valid[i] = T, True
            if not valid.any():
                raise DemoError(f"{folder}: no readable 4x4 pose for any of the {demo.num_frames} frames")
            # hold the last good pose through lost frames; `valid` tells which they are
            last = np.flatnonzero(valid)[0]
            for i in range(demo.num_frames):
                if valid[i]:
                    last = i
                else:
                    poses[i] = poses[last]
            tracks[name] = ObjectTrack(poses=poses, valid=valid, frame="camera")
        return tracks
