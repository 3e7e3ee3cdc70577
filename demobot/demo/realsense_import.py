"""Import an Intel RealSense recording (``.bag``, or ``.db3`` from SDK versions that write ROS 2 bags) into a
demo folder (:mod:`demobot.demo.format`).

The recording is played back through ``pyrealsense2`` (optional: ``pip install -e ".[realsense]"``, or
scripts/install.sh), as fast as it decodes; depth is aligned to the colour camera with ``rs.align``, K comes
from the colour stream's intrinsics, ``depth_scale`` from the depth sensor's depth units and ``fps`` from the
frame timestamps. Depth is written in the recording's own units, without rescaling.

    python -m demobot.demo.realsense_import rec.bag demos/mine --keyframes 30:grasp,60:lift --mesh base=base.obj
"""
from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from demobot.demo.format import FORMAT, FRAME_NAME, DemoError, open_demo
from demobot.errors import DemoBotError
from demobot.utils.io import atomic_dir

#: one wait for the next frame set (ms); a timeout ends the import only once the playback says it stopped
_WAIT_MS = 2000
#: how long a playback that has not stopped may deliver nothing before the import fails (s): a loaded machine
#: can stall the decoder for seconds, and treating that as the end would write a truncated demo that looks whole
_STALL_LIMIT_S = 60.0


class RealSenseImportError(DemoBotError):
    """A RealSense recording that cannot be imported; the message names the file and the reason."""


def _import_rs():
    try:
        import pyrealsense2 as rs
    except ImportError as e:
        raise RealSenseImportError(
            f"importing RealSense recordings needs the package 'pyrealsense2' ({e}); install it with "
            "pip install 'pyrealsense2==2.55.1.6486' (on Linux it also needs libusb: apt-get install libusb-1.0-0)"
        ) from None
    return rs


def _parse_keyframes(keyframes) -> list[tuple[int, str]]:
    """``"30:grasp,60:lift"``, or a list of (frame, label) pairs / ``{"frame", "label"}`` dicts."""
    if isinstance(keyframes, str):
        out = []
        for item in filter(None, (s.strip() for s in keyframes.split(","))):
            frame, sep, label = item.partition(":")
            if not sep or not label or not frame.strip().lstrip("-").isdigit():
                raise RealSenseImportError(f"keyframe {item!r}: expected FRAME:LABEL, e.g. 30:grasp")
            out.append((int(frame), label.strip()))
        return out
    return [(int(k["frame"]), str(k["label"])) if isinstance(k, dict) else (int(k[0]), str(k[1]))
            for k in keyframes]


def _parse_objects(objects) -> dict[str, Path]:
    """``{"name": mesh path}`` or a list of ``"name=path"`` strings."""
    if isinstance(objects, dict):
        return {str(k): Path(v) for k, v in objects.items()}
    out = {}
    for item in objects:
        name, sep, path = str(item).partition("=")
        if not sep or not name or not path:
            raise RealSenseImportError(f"object {item!r}: expected NAME=MESH_PATH, e.g. base=meshes/base.obj")
        out[name] = Path(path)
    return out


def import_realsense(bag_path, out_dir, keyframes, objects, T_world_cam=None, align_to_color: bool = True,
                     max_frames: int | None = None, task: str = "") -> Path:
    """Write the demo folder ``out_dir`` from the RealSense recording ``bag_path``; returns ``out_dir``.

    ``keyframes``: ``"30:grasp,60:lift"`` or [(frame, label)]; ``objects``: {name: mesh path} (meshes in
    metres; copied into ``meshes/``); ``T_world_cam``: 4x4 camera-to-world (identity if None);
    ``align_to_color=False`` keeps depth in the depth camera's pixels (only valid when both streams share
    one camera model, e.g. a recording made with the depth aligned already); ``max_frames``: stop after so
    many frames. The folder is written atomically and checked with :func:`open_demo` before it appears.
    Raises :class:`RealSenseImportError` (one line) for a file that is not a RealSense recording, a missing
    colour or depth stream, dropped frames, or bad keyframes/objects.
    """
    rs = _import_rs()
    bag_path, out_dir = Path(bag_path), Path(out_dir)
    if not bag_path.is_file():
        raise RealSenseImportError(f"{bag_path}: recording not found")
    kfs = _parse_keyframes(keyframes)
    objs = _parse_objects(objects)
    for name, mesh in objs.items():
        if not mesh.is_file():
            raise RealSenseImportError(f"mesh of object '{name}' not found: {mesh}")
    T = np.eye(4) if T_world_cam is None else np.asarray(T_world_cam, dtype=float)
    if T.shape != (4, 4):
        raise RealSenseImportError(f"T_world_cam: expected a 4x4 matrix, got shape {T.shape}")
    if max_frames is not None and max_frames < 1:
        raise RealSenseImportError(f"max_frames must be positive, got {max_frames}")

    import cv2

    pipe, cfg = rs.pipeline(), rs.config()
    try:
        cfg.enable_device_from_file(str(bag_path), repeat_playback=False)
        profile = pipe.start(cfg)
    except RuntimeError as e:
        raise RealSenseImportError(f"{bag_path}: not a readable RealSense recording ({e})") from None
    try:
        playback = profile.get_device().as_playback()
        playback.set_real_time(False)  # decode every frame, not wall-clock paced
        kinds = {s.stream_type() for s in profile.get_streams()}
        for stream, what in ((rs.stream.color, "colour"), (rs.stream.depth, "depth")):
            if stream not in kinds:
                raise RealSenseImportError(f"{bag_path}: the recording has no {what} stream "
                                           f"(streams: {sorted(str(k) for k in kinds)})")
        color_profile = profile.get_stream(rs.stream.color).as_video_stream_profile()
        intr = color_profile.get_intrinsics()
        K = np.array([[intr.fx, 0.0, intr.ppx], [0.0, intr.fy, intr.ppy], [0.0, 0.0, 1.0]])
        width, height = int(intr.width), int(intr.height)
        # depth units are a float32 option: 0.0010000000474974513 -> 0.001
        depth_scale = float(f"{profile.get_device().first_depth_sensor().get_depth_scale():.7g}")
        align = rs.align(rs.stream.color) if align_to_color else None

        with atomic_dir(out_dir) as tmp:
            (tmp / "rgb").mkdir()
            (tmp / "depth").mkdir()
            (tmp / "meshes").mkdir()
            stamps, numbers, n, stalled_s = [], [], 0, 0.0
            while max_frames is None or n < max_frames:
                ok, frames = pipe.try_wait_for_frames(_WAIT_MS)
                if not ok:
                    if playback.current_status() == rs.playback_status.stopped:
                        break
                    stalled_s += _WAIT_MS / 1000.0
                    if stalled_s >= _STALL_LIMIT_S:
                        raise RealSenseImportError(f"{bag_path}: playback delivered nothing for {stalled_s:.0f} s "
                                                   f"after frame set {n} but did not stop")
                    continue
                stalled_s = 0.0
                if align is not None:
                    frames = align.process(frames)
                color, depth = frames.get_color_frame(), frames.get_depth_frame()
                if not color or not depth:
                    raise RealSenseImportError(f"{bag_path}: frame set {n} lacks its "
                                               f"{'colour' if not color else 'depth'} frame")
                rgb = np.asanyarray(color.get_data())
                fmt = color.get_profile().format()
                if fmt == rs.format.bgr8:
                    bgr = rgb
                elif fmt == rs.format.rgb8:
                    bgr = rgb[..., ::-1]
                else:
                    raise RealSenseImportError(f"{bag_path}: colour format {fmt} is not supported "
                                               "(record the colour stream as RGB8 or BGR8)")
                d = np.asanyarray(depth.get_data())
                if d.shape != (height, width):
                    raise RealSenseImportError(
                        f"{bag_path}: depth frames are {d.shape[1]}x{d.shape[0]}, colour {width}x{height}; "
                        "import with align_to_color=True")
                cv2.imwrite(str(tmp / "rgb" / FRAME_NAME.format(n)), np.ascontiguousarray(bgr))
                cv2.imwrite(str(tmp / "depth" / FRAME_NAME.format(n)), np.ascontiguousarray(d, dtype=np.uint16))
                stamps.append(color.get_timestamp())
                numbers.append(color.get_frame_number())
                n += 1
            if n == 0:
                raise RealSenseImportError(f"{bag_path}: the recording plays back no frames")
            gaps = np.diff(np.asarray(numbers, dtype=np.int64))
            dropped = int(np.clip(gaps - 1, 0, None).sum()) if n > 1 else 0
            if dropped or (gaps <= 0).any():
                raise RealSenseImportError(
                    f"{bag_path}: {dropped} colour frames dropped in {n} imported (frame numbers "
                    f"{numbers[0]}..{numbers[-1]}{', out of order' if (gaps <= 0).any() else ''}); "
                    "re-record, or trim the recording")
            fps = _fps(stamps, color_profile.fps(), bag_path)
            bad = [f for f, _ in kfs if not 0 <= f < n]
            if bad:
                raise RealSenseImportError(f"keyframes {bad} outside the imported frames 0..{n - 1}")
            meshes = []
            for name, src in objs.items():
                dst = f"meshes/{name}{src.suffix or '.obj'}"
                shutil.copyfile(src, tmp / dst)
                meshes.append({"name": name, "mesh": dst})
            meta = {"format": FORMAT, "task": task, "fps": fps, "num_frames": n,
                    "source": f"realsense:{bag_path.name}",
                    "camera": {"K": K.tolist(), "width": width, "height": height, "depth_scale": depth_scale,
                               "T_world_cam": T.tolist()},
                    "rgb": "rgb", "depth": "depth",
                    "keyframes": [{"frame": f, "label": label} for f, label in kfs], "objects": meshes}
            (tmp / "demo.json").write_text(json.dumps(meta, indent=2))
            try:
                open_demo(tmp)
            except DemoError as e:
                raise RealSenseImportError(f"{bag_path}: the imported demo does not check: {e}") from None
    finally:
        pipe.stop()
    return out_dir


def _fps(stamps: list[float], nominal: float, bag_path: Path) -> float:
    """Frames per second from the colour timestamps (ms); the stream's nominal rate for a single frame."""
    if len(stamps) < 2:
        return float(nominal)
    dt = np.diff(np.asarray(stamps, dtype=float))
    if not (dt > 0).all():
        raise RealSenseImportError(f"{bag_path}: colour timestamps are not increasing")
    return round(float(1000.0 / np.median(dt)), 6)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m demobot.demo.realsense_import", description=__doc__.split("\n")[0])
    p.add_argument("bag", help="RealSense recording (.bag / .db3)")
    p.add_argument("out_dir", help="demo folder to write (replaced if it exists)")
    p.add_argument("--keyframes", default="", help="FRAME:LABEL,... e.g. 30:grasp,60:lift")
    p.add_argument("--mesh", action="append", default=[], metavar="NAME=PATH", help="object mesh (metres); repeat")
    p.add_argument("--task", default="", help="task name stored in demo.json")
    p.add_argument("--T-world-cam", default=None, metavar="FILE", help="4x4 camera-to-world (.npy or text)")
    p.add_argument("--no-align", action="store_true", help="keep depth in the depth camera's pixels")
    p.add_argument("--max-frames", type=int, default=None)
    a = p.parse_args(argv)
    try:
        T = None
        if a.T_world_cam:
            T = np.load(a.T_world_cam) if a.T_world_cam.endswith(".npy") else np.loadtxt(a.T_world_cam)
        out = import_realsense(a.bag, a.out_dir, a.keyframes, a.mesh, T_world_cam=T, align_to_color=not a.no_align,
                               max_frames=a.max_frames, task=a.task)
    except (DemoBotError, OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    demo = open_demo(out, check_frames=False)
    print(f"{out}: {demo.num_frames} frames at {demo.fps:.2f} fps, {demo.camera.width}x{demo.camera.height}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
