"""Import per-frame object masks from Segment-and-Track-Anything (SAM-Track).

SAM-Track's demo writes one indexed (palette, PIL mode 'P') PNG per frame,
``save_prediction(pred_mask, output_dir, str(frame_idx).zfill(5) + '.png')``: each pixel's value is the
tracked object's id, 0 = background. DemoBot reads such a folder (``<demo>/sam_track/00000.png``, six-digit
names ``000000.png`` are accepted too) and maps ids to the task's objects with ``ids`` (object -> id).
Greyscale 8/16-bit id PNGs work as well; colour (RGB) PNGs do not, since their colours are not ids.

OpenCV converts palette PNGs to BGR colours, so the indices are read with PIL (installed with matplotlib).
"""
from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from demobot.errors import DemoBotError

log = logging.getLogger(__name__)

NAMES = ("{:05d}.png", "{:06d}.png")  # SAM-Track's zfill(5), and DemoBot's own frame names


class MaskError(DemoBotError):
    """A SAM-Track mask folder or file that cannot be used; the message names the file."""


@dataclass
class ObjectMasks:
    """Per object, a [H,W] bool mask per frame, or None where the frame has no mask file."""
    masks: dict[str, list[np.ndarray | None]]
    missing_frames: int = 0  # frames without a mask file
    unknown_ids: list[int] = field(default_factory=list)  # ids in the PNGs that no object maps to

    def get(self, name: str, i: int) -> np.ndarray | None:
        m = self.masks.get(name)
        return None if m is None else m[i]


def read_id_png(path) -> np.ndarray:
    """The id image [H,W] (integer) of one PNG: palette indices for 'P' mode, values for greyscale."""
    path = Path(path)
    try:
        from PIL import Image
    except ImportError:  # pragma: no cover - PIL comes with matplotlib
        import cv2

        a = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
        if a is None:
            raise MaskError(f"{path}: unreadable mask PNG") from None
        if a.ndim != 2:
            raise MaskError(f"{path}: mask is {a.ndim}-channel; without PIL only greyscale id PNGs can be read")
        return a
    try:
        with Image.open(path) as im:
            mode = im.mode
            a = np.asarray(im)
    except (OSError, ValueError) as e:
        raise MaskError(f"{path}: unreadable mask PNG ({e})") from None
    if mode not in ("P", "L", "I", "I;16", "I;16B", "1"):
        raise MaskError(f"{path}: mask PNG is mode '{mode}'; SAM-Track id masks are indexed ('P') or greyscale "
                        f"PNGs whose pixel values are object ids")
    return a.astype(np.int32) if a.dtype == bool else a


def load_sam_track_masks(folder, num_frames: int, size: tuple[int, int], ids: Mapping[str, int]) -> ObjectMasks:
    """Read ``folder/00000.png`` ... for frames ``0..num_frames-1``.

    ``size``: (width, height) every mask must have (the camera's); ``ids``: object name -> SAM-Track id.
    Returns per object a bool mask per frame; frames without a file get None (counted in
    ``missing_frames``). Ids found in the PNGs that no object maps to are warned about once.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise MaskError(f"{folder}: SAM-Track mask folder not found (object_estimator.masks.dir)")
    ids = {str(k): int(v) for k, v in dict(ids or {}).items()}
    if not ids:
        raise MaskError(f"{folder}: object_estimator.masks.ids is empty: map each object to its SAM-Track id")
    if any(v <= 0 for v in ids.values()):
        raise MaskError(f"{folder}: object_estimator.masks.ids {ids}: ids must be positive (0 is the background)")
    w, h = int(size[0]), int(size[1])
    masks: dict[str, list[np.ndarray | None]] = {n: [None] * num_frames for n in ids}
    missing, seen = 0, set()
    for i in range(num_frames):
        path = next((folder / p.format(i) for p in NAMES if (folder / p.format(i)).is_file()), None)
        if path is None:
            missing += 1
            continue
        a = read_id_png(path)
        if a.ndim != 2 or a.shape != (h, w):
            got = "x".join(str(s) for s in a.shape[1::-1]) if a.ndim >= 2 else str(a.shape)
            raise MaskError(f"{path}: mask is {got}, expected {w}x{h} (the camera's width x height)")
        seen.update(int(v) for v in np.unique(a))
        for n, k in ids.items():
            masks[n][i] = a == k
    unknown = sorted(seen - set(ids.values()) - {0})
    if unknown:
        log.warning("%s: SAM-Track ids %s map to no object (object_estimator.masks.ids=%s); ignored",
                    folder, unknown, ids)
    if missing == num_frames:
        raise MaskError(f"{folder}: none of the {num_frames} mask files found (expected {NAMES[0].format(0)} ...)")
    if missing:
        log.warning("%s: %d of %d frames have no mask file", folder, missing, num_frames)
    return ObjectMasks(masks=masks, missing_frames=missing, unknown_ids=unknown)


def masks_config(masks) -> tuple[str | None, dict[str, int]]:
    """``object_estimator.masks`` -> (dir or None, ids); accepts None or a mapping {dir, ids}."""
    if masks is None:
        return None, {}
    if not isinstance(masks, Mapping):
        raise MaskError(f"object_estimator.masks must be a mapping {{dir, ids}}, got {masks!r}")
    unknown = set(masks) - {"dir", "ids"}
    if unknown:
        raise MaskError(f"object_estimator.masks: unknown keys {sorted(unknown)} (expected dir, ids)")
    d = masks.get("dir")
    return (None if d in (None, "") else str(d)), {str(k): int(v) for k, v in dict(masks.get("ids") or {}).items()}


def load_demo_masks(demo, masks) -> ObjectMasks | None:
    """The masks that ``object_estimator.masks`` names for ``demo`` (``dir`` relative to the demo folder), or None."""
    d, ids = masks_config(masks)
    if d is None:
        return None
    folder = Path(d) if Path(d).is_absolute() else demo.root / d
    absent = sorted(set(ids) - set(demo.objects))
    if absent:
        log.warning("object_estimator.masks.ids names %s, not objects of this demo %s", absent, sorted(demo.objects))
    unmapped = sorted(set(demo.objects) - set(ids))
    if unmapped:
        log.warning("objects %s have no SAM-Track id (object_estimator.masks.ids): they use no masks", unmapped)
    return load_sam_track_masks(folder, demo.num_frames, (demo.camera.width, demo.camera.height), ids)


def silhouette(mesh, T_cam_obj: np.ndarray, K: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """[H,W] bool: pixels covered by ``mesh`` at ``T_cam_obj`` (no occlusion), by filling its projected triangles."""
    import cv2

    w, h = int(size[0]), int(size[1])
    v = np.asarray(mesh.vertices) @ T_cam_obj[:3, :3].T + T_cam_obj[:3, 3]
    out = np.zeros((h, w), np.uint8)
    tri = v[np.asarray(mesh.faces)]
    front = (tri[..., 2] > 1e-3).all(1)
    tri = tri[front]
    if not len(tri):
        return out.astype(bool)
    uv = tri[..., :2] / tri[..., 2:3] * [K[0, 0], K[1, 1]] + [K[0, 2], K[1, 2]]
    for t in np.round(uv * 4).astype(np.int32):  # one by one: fillPoly on many polygons fills even-odd
        cv2.fillConvexPoly(out, t, 1, shift=2)
    return out.astype(bool)


def iou(a: np.ndarray, b: np.ndarray) -> float:
    u = np.logical_or(a, b).sum()
    return float(np.logical_and(a, b).sum() / u) if u else 1.0
