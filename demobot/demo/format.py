"""The demo folder: RGB-D frames of one camera, its calibration, keyframes and the objects' meshes.

    <demo>/demo.json       {"format": "demobot-demo-1", "task", "fps", "num_frames", "source",
                            "camera": {"K": 3x3, "width", "height", "depth_scale", "T_world_cam": 4x4},
                            "rgb": "rgb" (PNG folder) | "rgb.mp4", "depth": "depth",
                            "keyframes": [{"frame", "label"}], "objects": [{"name", "mesh"}]}
    <demo>/rgb/000000.png  8-bit colour frames (or one mp4)
    <demo>/depth/000000.png  uint16 depth aligned to the colour camera, depth_scale metres per unit
                             (0.001: millimetres), 0 = invalid
    <demo>/meshes/*.obj    object meshes in metres, object frame
    <demo>/ground_truth.npz  optional (synthetic demos): per-frame hand parameters, 3D joints, object poses

Camera frames follow OpenCV (x right, y down, z forward); T_world_cam maps camera to world.
:func:`open_demo` checks all of it up front and names the file and field of anything wrong.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from demobot.errors import DemoBotError
from demobot.utils.io import atomic_dir

FORMAT = "demobot-demo-1"
FRAME_NAME = "{:06d}.png"


class DemoError(DemoBotError):
    """A demo folder that is incomplete or inconsistent; the message names the file and field."""


@dataclass
class Camera:
    K: np.ndarray  # [3,3]
    width: int
    height: int
    depth_scale: float  # metres per depth unit
    T_world_cam: np.ndarray  # [4,4]

    def to_json(self) -> dict:
        return {"K": self.K.tolist(), "width": self.width, "height": self.height, "depth_scale": self.depth_scale,
                "T_world_cam": self.T_world_cam.tolist()}


@dataclass
class Keyframe:
    frame: int
    label: str


@dataclass
class Demo:
    root: Path
    task: str
    fps: float
    num_frames: int
    camera: Camera
    keyframes: list[Keyframe]
    objects: dict[str, Path]  # name -> mesh file
    rgb_source: str
    depth_source: str
    source: str = "unknown"
    meta: dict = field(default_factory=dict)

    # --- frames ----------------------------------------------------------------------------------
    def rgb(self, i: int) -> np.ndarray:
        """Frame ``i`` as [H,W,3] uint8 in RGB order."""
        import cv2

        if self.rgb_source.endswith(".mp4"):
            cap = self._video
            cap.set(cv2.CAP_PROP_POS_FRAMES, i)
            ok, img = cap.read()
            if not ok:
                raise DemoError(f"{self.root / self.rgb_source}: frame {i} cannot be decoded")
        else:
            path = self.root / self.rgb_source / FRAME_NAME.format(i)
            img = cv2.imread(str(path), cv2.IMREAD_COLOR)
            if img is None:
                raise DemoError(f"{path}: unreadable colour frame")
        self._check_size(img, f"{self.rgb_source} frame {i}")
        return img[..., ::-1].copy()

    def depth_raw(self, i: int) -> np.ndarray:
        import cv2

        path = self.root / self.depth_source / FRAME_NAME.format(i)
        d = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
        if d is None:
            raise DemoError(f"{path}: unreadable depth frame")
        if d.dtype != np.uint16 or d.ndim != 2:
            raise DemoError(f"{path}: depth must be single-channel uint16, got {d.dtype} with shape {d.shape}")
        self._check_size(d, f"{self.depth_source} frame {i}")
        return d

    def depth(self, i: int) -> np.ndarray:
        """Frame ``i`` depth in metres [H,W] float32, 0 where invalid."""
        return self.depth_raw(i).astype(np.float32) * np.float32(self.camera.depth_scale)

    def _check_size(self, img: np.ndarray, what: str) -> None:
        h, w = img.shape[:2]
        if (w, h) != (self.camera.width, self.camera.height):
            raise DemoError(f"{self.root}: {what} is {w}x{h}, camera.width/height say "
                            f"{self.camera.width}x{self.camera.height}")

    @cached_property
    def _video(self):
        import cv2

        cap = cv2.VideoCapture(str(self.root / self.rgb_source))
        if not cap.isOpened():
            raise DemoError(f"{self.root / self.rgb_source}: cannot open video")
        return cap

    def mesh(self, name: str):
        import trimesh

        return _load_mesh(self.objects[name], trimesh)

    def ground_truth(self) -> dict | None:
        path = self.root / "ground_truth.npz"
        if not path.exists():
            return None
        with np.load(path, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}


def _load_mesh(path: Path, trimesh):
    try:
        mesh = trimesh.load(path, force="mesh")
    except Exception as e:  # trimesh raises many kinds
        raise DemoError(f"{path}: mesh does not load ({type(e).__name__}: {e})") from None
    if len(mesh.faces) == 0 or not np.isfinite(mesh.vertices).all():
        raise DemoError(f"{path}: mesh is empty or has non-finite vertices")
    if mesh.extents.max() > 2.0:
        raise DemoError(f"{path}: mesh spans {mesh.extents.max():.1f} units; meshes must be in metres")
    return mesh


def _field(meta: dict, key: str, where: str):
    if key not in meta:
        raise DemoError(f"{where}: missing field '{key}'")
    return meta[key]


def _matrix(value, shape, where: str) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise DemoError(f"{where}: not a numeric {shape[0]}x{shape[1]} matrix") from None
    if a.shape != shape:
        raise DemoError(f"{where}: expected shape {shape}, got {a.shape}")
    if not np.isfinite(a).all():
        raise DemoError(f"{where}: has non-finite entries")
    return a


def _count_frames(folder: Path) -> int:
    return len(list(folder.glob("*.png")))


def open_demo(root, check_frames: bool = True) -> Demo:
    """Read and validate a demo folder; raise DemoError naming the file and field of any fault."""
    root = Path(root)
    meta_path = root / "demo.json"
    if not meta_path.is_file():
        raise DemoError(f"{meta_path}: not found (is {root} a demo folder?)")
    try:
        meta = json.loads(meta_path.read_text())
    except json.JSONDecodeError as e:
        raise DemoError(f"{meta_path}: not valid JSON ({e})") from None
    where = str(meta_path)
    if meta.get("format") != FORMAT:
        raise DemoError(f"{where}: field 'format' is {meta.get('format')!r}, expected {FORMAT!r}")
    cam = _field(meta, "camera", where)
    K = _matrix(_field(cam, "K", f"{where} camera"), (3, 3), f"{where}: camera.K")
    if not (K[0, 0] > 0 and K[1, 1] > 0 and np.allclose(K[2], [0, 0, 1])):
        raise DemoError(f"{where}: camera.K needs positive focal lengths and a last row [0, 0, 1]")
    T = _matrix(_field(cam, "T_world_cam", f"{where} camera"), (4, 4), f"{where}: camera.T_world_cam")
    R = T[:3, :3]
    if not (np.allclose(R @ R.T, np.eye(3), atol=1e-4) and np.linalg.det(R) > 0 and np.allclose(T[3], [0, 0, 0, 1])):
        raise DemoError(f"{where}: camera.T_world_cam is not a rigid transform")
    width, height = int(_field(cam, "width", f"{where} camera")), int(_field(cam, "height", f"{where} camera"))
    scale = float(_field(cam, "depth_scale", f"{where} camera"))
    if not (0 < scale < 1):
        raise DemoError(f"{where}: camera.depth_scale {scale} must be metres per unit (0.001 for millimetres)")
    camera = Camera(K=K, width=width, height=height, depth_scale=scale, T_world_cam=T)

    n = int(_field(meta, "num_frames", where))
    fps = float(_field(meta, "fps", where))
    if n < 1 or not fps > 0:
        raise DemoError(f"{where}: num_frames ({n}) and fps ({fps}) must be positive")
    rgb, depth = str(meta.get("rgb", "rgb")), str(meta.get("depth", "depth"))
    kfs = [Keyframe(int(k["frame"]), str(k["label"])) for k in _field(meta, "keyframes", where)]
    frames = [k.frame for k in kfs]
    if frames != sorted(set(frames)):
        raise DemoError(f"{where}: keyframes must be strictly increasing, got {frames}")
    if frames and (frames[0] < 0 or frames[-1] >= n):
        raise DemoError(f"{where}: keyframes {frames} outside frames 0..{n - 1}")
    objects = {}
    for o in _field(meta, "objects", where):
        p = root / _field(o, "mesh", f"{where} objects[]")
        if not p.is_file():
            raise DemoError(f"{where}: mesh of object '{o.get('name')}' not found: {p}")
        objects[str(_field(o, "name", f"{where} objects[]"))] = p

    demo = Demo(root=root, task=str(meta.get("task", "")), fps=fps, num_frames=n, camera=camera, keyframes=kfs,
                objects=objects, rgb_source=rgb, depth_source=depth, source=str(meta.get("source", "unknown")),
                meta=meta)
    if check_frames:
        _check_frames(demo)
    return demo


def _check_frame_folder(folder: Path, n: int, what: str, field: str) -> None:
    if not folder.is_dir():
        raise DemoError(f"{folder}: {what} frame folder not found (demo.json field '{field}')")
    missing = [i for i in range(n) if not (folder / FRAME_NAME.format(i)).is_file()]
    if missing:
        raise DemoError(f"{folder}: {len(missing)} of {n} {what} frames missing, first {FRAME_NAME.format(missing[0])}")


def _check_frames(demo: Demo) -> None:
    root, n = demo.root, demo.num_frames
    if not demo.rgb_source.endswith(".mp4"):
        _check_frame_folder(root / demo.rgb_source, n, "colour", "rgb")
    else:
        import cv2

        frames = int(demo._video.get(cv2.CAP_PROP_FRAME_COUNT))
        if frames != n:
            raise DemoError(f"{root / demo.rgb_source}: {frames} frames, demo.json num_frames says {n}")
    folder = root / demo.depth_source
    _check_frame_folder(folder, n, "depth", "depth")
    extra = _count_frames(folder) - n
    if extra > 0:
        raise DemoError(f"{folder}: {extra} more depth frames than num_frames={n} (RGB/depth count mismatch?)")
    demo.rgb(0)
    d = demo.depth(0)
    valid = d[d > 0]
    if valid.size < 0.05 * d.size:
        raise DemoError(f"{folder / FRAME_NAME.format(0)}: fewer than 5 % valid depth pixels")
    med = float(np.median(valid))
    if not 0.1 < med < 10.0:  # a tabletop scene seen by a depth camera lies within these
        raise DemoError(f"{folder / FRAME_NAME.format(0)}: median depth {med:.3g} m with camera.depth_scale="
                        f"{demo.camera.depth_scale}: wrong depth unit?")
    import trimesh

    for name, path in demo.objects.items():
        _load_mesh(path, trimesh)


def write_demo(root, *, task: str, fps: float, camera: Camera, keyframes, objects: dict, rgb_frames, depth_frames,
               source: str, ground_truth: dict | None = None, extra: dict | None = None) -> Path:
    """Write a demo folder atomically: everything goes into a temporary sibling that is renamed at the end.

    ``objects``: name -> trimesh mesh; ``rgb_frames``: iterable of [H,W,3] uint8 RGB;
    ``depth_frames``: iterable of [H,W] float metres (0 = invalid); ``ground_truth``: a dict of arrays, or
    a callable returning one once the frames are written (for truth computed while rendering).
    """
    import cv2

    root = Path(root)
    with atomic_dir(root) as tmp:
        (tmp / "rgb").mkdir()
        (tmp / "depth").mkdir()
        (tmp / "meshes").mkdir()
        n = 0
        for i, (rgb, depth) in enumerate(zip(rgb_frames, depth_frames)):
            cv2.imwrite(str(tmp / "rgb" / FRAME_NAME.format(i)), np.ascontiguousarray(rgb[..., ::-1]))
            units = np.round(np.nan_to_num(depth, nan=0.0) / camera.depth_scale)
            cv2.imwrite(str(tmp / "depth" / FRAME_NAME.format(i)), np.clip(units, 0, 65535).astype(np.uint16))
            n += 1
        meshes = []
        for name, mesh in objects.items():
            mesh.export(tmp / "meshes" / f"{name}.obj")
            meshes.append({"name": name, "mesh": f"meshes/{name}.obj"})
        meta = {"format": FORMAT, "task": task, "fps": fps, "num_frames": n, "source": source,
                "camera": camera.to_json(), "rgb": "rgb", "depth": "depth",
                "keyframes": [{"frame": int(k.frame), "label": k.label} for k in keyframes], "objects": meshes,
                **(extra or {})}
        if callable(ground_truth):
            ground_truth = ground_truth()
        if ground_truth is not None:
            np.savez_compressed(tmp / "ground_truth.npz", **ground_truth)
        (tmp / "demo.json").write_text(json.dumps(meta, indent=2))
    return root
