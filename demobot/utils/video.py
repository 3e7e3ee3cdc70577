"""MP4 files from RGB frames, and rollout videos rendered from a joint trajectory with MuJoCo (offscreen).

A video is written under a temporary name and renamed when complete, so a run killed mid-video never
leaves a half file that looks like a finished one.
"""
from __future__ import annotations

import os
import tempfile
import warnings
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from demobot.errors import DemoBotError

GL_HINT = ("set MUJOCO_GL=egl (before mujoco is imported) and install libegl1 libegl-mesa0 libgl1-mesa-dri "
           "(apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri)")


class RenderUnavailable(DemoBotError):
    """No OpenGL context for offscreen rendering here; callers may warn and skip the video."""


def write_mp4(frames: Iterable[np.ndarray], path, fps: float) -> Path:
    """Write HxWx3 uint8 RGB ``frames`` to ``path`` (MPEG-4 part 2, fourcc mp4v); the size is the first frame's."""
    import cv2

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # the temporary name keeps the .mp4 suffix: OpenCV picks the container from the extension
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=".mp4")
    os.close(fd)
    writer, size, count = None, None, 0
    try:
        for frame in frames:
            frame = _check_frame(frame, path, count, size)
            if writer is None:
                size = frame.shape[1], frame.shape[0]
                writer = cv2.VideoWriter(tmp, cv2.VideoWriter_fourcc(*"mp4v"), float(fps), size)
                if not writer.isOpened():
                    raise DemoBotError(f"video {path}: OpenCV cannot open an mp4v writer ({size[0]}x{size[1]} at {fps} fps)")
            writer.write(cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))  # OpenCV writes BGR
            count += 1
        if writer is None:
            raise DemoBotError(f"video {path}: no frames to write")
        writer.release()
        writer = None
        os.replace(tmp, path)
    except BaseException:
        if writer is not None:
            writer.release()
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _check_frame(frame, path: Path, index: int, size: tuple[int, int] | None) -> np.ndarray:
    """OpenCV silently drops a frame of the wrong size or type; here it is an error naming the frame."""
    frame = np.ascontiguousarray(frame)
    if frame.dtype != np.uint8 or frame.ndim != 3 or frame.shape[2] != 3:
        raise DemoBotError(f"video {path}: frame {index} must be HxWx3 uint8 RGB, got {frame.dtype} {frame.shape}")
    if size is not None and (frame.shape[1], frame.shape[0]) != size:
        raise DemoBotError(f"video {path}: frame {index} is {frame.shape[1]}x{frame.shape[0]}, "
                           f"the video is {size[0]}x{size[1]}")
    return frame


def render_qpos(model, qpos: np.ndarray, path, fps: float = 30, camera: str | int = "front",
                width: int = 640, height: int = 480) -> Path:
    """Render each row of ``qpos`` [T, nq] (positions set, ``mj_forward``, render) into an MP4 at ``path``.

    ``camera``: a camera name or id of ``model``; where it does not exist, a free camera looking at the
    model's centre (with a warning). Raises RenderUnavailable where no GL context can be made.
    """
    import mujoco

    qpos = np.asarray(qpos, dtype=np.float64)
    if qpos.ndim != 2 or qpos.shape[1] != model.nq:
        raise DemoBotError(f"video {path}: qpos must be [T, nq={model.nq}], got {list(qpos.shape)}")
    renderer = _renderer(model, width, height)
    try:
        cam = _camera(model, camera)
        data = mujoco.MjData(model)

        def frames():
            for q in qpos:
                data.qpos[:] = q
                mujoco.mj_forward(model, data)
                renderer.update_scene(data, camera=cam)
                yield renderer.render()

        return write_mp4(frames(), path, fps)
    finally:
        renderer.close()


def _renderer(model, width: int, height: int):
    """A mujoco.Renderer of this size; the model's offscreen buffer is enlarged only while it is made."""
    import mujoco

    vis = model.vis.global_
    old = vis.offwidth, vis.offheight
    vis.offwidth, vis.offheight = max(old[0], width), max(old[1], height)
    try:
        return mujoco.Renderer(model, height, width)
    except Exception as e:  # noqa: BLE001 -- each GL backend fails differently (FatalError, AttributeError, RuntimeError)
        backend = os.environ.get("MUJOCO_GL", "unset")
        raise RenderUnavailable(f"offscreen rendering unavailable (MUJOCO_GL={backend}: {type(e).__name__}: "
                                f"{str(e).strip()[:160]}); {GL_HINT}") from None
    finally:
        vis.offwidth, vis.offheight = old  # the caller's model is left as it was


def _camera(model, camera: str | int):
    """The camera id to render from, or a free camera on the model's centre where ``camera`` is not one."""
    import mujoco

    if isinstance(camera, str):
        cam_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
    else:
        cam_id = int(camera) if -1 <= int(camera) < model.ncam else -2
    if cam_id >= 0:
        return cam_id
    if cam_id != -1 or isinstance(camera, str):  # -1 as an id is MuJoCo's own "free camera"
        warnings.warn(f"camera {camera!r} not in the model; rendering from a free camera on its centre", stacklevel=3)
    free = mujoco.MjvCamera()
    mujoco.mjv_defaultFreeCamera(model, free)  # looks at model.stat.center from 1.5 extents away
    return free
