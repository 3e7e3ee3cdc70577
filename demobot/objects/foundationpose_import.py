"""``object_estimator=foundationpose_import``: read FoundationPose's per-frame output.

FoundationPose's demo writes ``ob_in_cam/<frame id>.txt``, one 4x4 object-to-camera matrix (metres)
per frame. DemoBot expects one such folder per object: ``<demo>/<root>/<object>/ob_in_cam/000000.txt``.
Frames without a file, or with a matrix that is not a finite rigid transform, are marked invalid
(lost) and reported, never filled silently.

With ``masks.dir`` set (SAM-Track id masks, :mod:`demobot.objects.masks`), a frame whose mask of the
object has fewer than ``min_mask_pixels`` pixels (the object is not visible) is marked invalid too, and
``self.report`` gives per object the frames so flagged and the IoU between the mask and the silhouette
of the mesh at FoundationPose's pose (projected with K, occlusion not modelled: hands lower it).
"""
from __future__ import annotations

import logging

import numpy as np

from demobot.demo.format import FRAME_NAME, DemoError
from demobot.objects.masks import iou, load_demo_masks, masks_config, silhouette
from demobot.objects.registry import OBJECT_ESTIMATOR
from demobot.objects.track import ObjectTrack

log = logging.getLogger(__name__)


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
    def __init__(self, root: str = "foundationpose", masks: dict | None = None, min_mask_pixels: int = 20):
        self.root, self.min_mask_pixels = root, min_mask_pixels
        masks_config(masks)  # a malformed masks block fails at build time
        self.masks = masks
        self.report: dict = {}

    def estimate(self, demo, context: dict | None = None) -> dict[str, ObjectTrack]:
        tracks = {}
        masks = load_demo_masks(demo, self.masks)
        self.report = {}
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
            measured = valid.copy()
            rep = {"frames_missing_pose": int((~valid).sum())}
            if masks is not None and name in masks.masks:
                size = (demo.camera.width, demo.camera.height)
                mesh, ious, hidden = demo.mesh(name), [], 0
                for i in range(demo.num_frames):
                    m = masks.get(name, i)
                    if m is None or not valid[i]:
                        continue
                    if m.sum() < self.min_mask_pixels:  # SAM-Track does not see it: not a measurement
                        valid[i], hidden = False, hidden + 1
                    else:
                        ious.append(iou(m, silhouette(mesh, poses[i], demo.camera.K, size)))
                rep.update(frames_not_visible=hidden, mask_frames=len(ious) + hidden,
                           mask_iou_mean=float(np.mean(ious)) if ious else None,
                           mask_iou_median=float(np.median(ious)) if ious else None)
                log.info("foundationpose_import %s: %d frames not visible in the masks, mask IoU mean %s", name,
                         hidden, "n/a" if not ious else f"{np.mean(ious):.2f}")
            self.report[name] = rep
            # hold the last read pose through frames without one; `valid` tells which frames are measured
            last = np.flatnonzero(measured)[0]
            for i in range(demo.num_frames):
                if measured[i]:
                    last = i
                else:
                    poses[i] = poses[last]
            tracks[name] = ObjectTrack(poses=poses, valid=valid, frame="camera")
        return tracks
