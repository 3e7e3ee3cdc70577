import numpy as np
import pytest

from demobot.errors import DemoBotError
from demobot.utils import video
from demobot.utils.video import RenderUnavailable, render_qpos, write_mp4

cv2 = pytest.importorskip("cv2")
mujoco = pytest.importorskip("mujoco")

FALLING_BOX = """
<mujoco>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom type="plane" size="2 2 0.1" rgba="0.5 0.5 0.5 1"/>
    <camera name="front" pos="0 -3 0.6" xyaxes="1 0 0 0 0.05 1"/>
    <body name="box" pos="0 0 1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1" rgba="0.9 0.2 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
"""


def _read(path):
    cap = cv2.VideoCapture(str(path))
    frames = []
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        frames.append(frame)
    cap.release()
    return frames


def _falling(model, n=10):
    """qpos of a box falling from 1 m towards the floor."""
    qpos = np.tile(model.qpos0, (n, 1))
    qpos[:, 2] = np.linspace(1.0, 0.1, n)
    return qpos


def _render(*args, **kwargs):
    try:
        return render_qpos(*args, **kwargs)
    except RenderUnavailable as e:
        pytest.skip(str(e))


def test_render_falling_box(tmp_path):
    model = mujoco.MjModel.from_xml_string(FALLING_BOX)
    path = _render(model, _falling(model), tmp_path / "box.mp4", fps=10, camera="front", width=160, height=120)
    frames = _read(path)
    assert len(frames) == 10
    assert frames[0].shape == (120, 160, 3)
    assert max(np.abs(f.astype(int) - frames[0]).max() for f in frames[1:]) > 50  # the box moves
    assert [p.name for p in tmp_path.iterdir()] == ["box.mp4"]  # no temporary file left


def test_missing_camera_falls_back_to_free_camera(tmp_path):
    model = mujoco.MjModel.from_xml_string(FALLING_BOX)
    with pytest.warns(UserWarning, match="'side'"):
        path = _render(model, _falling(model, 3), tmp_path / "free.mp4", camera="side", width=800, height=600)
    frames = _read(path)
    assert len(frames) == 3 and frames[0].shape == (600, 800, 3)
    assert model.vis.global_.offwidth == 640  # enlarged only while the renderer was made


def test_bad_qpos_shape(tmp_path):
    model = mujoco.MjModel.from_xml_string(FALLING_BOX)
    with pytest.raises(DemoBotError, match=r"nq=7"):
        render_qpos(model, np.zeros((4, 3)), tmp_path / "x.mp4")


def test_no_gl_context_is_render_unavailable(tmp_path, monkeypatch):
    def no_gl(*args, **kwargs):
        raise mujoco.FatalError("an OpenGL platform library has not been loaded into this process")

    monkeypatch.setattr(mujoco, "Renderer", no_gl)
    model = mujoco.MjModel.from_xml_string(FALLING_BOX)
    with pytest.raises(RenderUnavailable, match="MUJOCO_GL=egl.*libegl1"):
        render_qpos(model, _falling(model, 2), tmp_path / "x.mp4")
    assert not list(tmp_path.iterdir())


def test_write_mp4_round_trip_and_errors(tmp_path):
    frames = [np.full((48, 64, 3), (i * 20, 100, 200 - i * 20), np.uint8) for i in range(5)]
    path = write_mp4(iter(frames), tmp_path / "sub" / "v.mp4", fps=25)
    back = _read(path)
    assert len(back) == 5 and back[0].shape == (48, 64, 3)
    assert abs(int(back[0][10, 10, 2]) - 0) < 12 and abs(int(back[0][10, 10, 0]) - 200) < 12  # RGB -> BGR
    with pytest.raises(DemoBotError, match="no frames"):
        write_mp4([], tmp_path / "empty.mp4", fps=25)
    with pytest.raises(DemoBotError, match="frame 1 is 32x48"):
        write_mp4([frames[0], np.zeros((48, 32, 3), np.uint8)], tmp_path / "mixed.mp4", fps=25)
    with pytest.raises(DemoBotError, match="uint8"):
        write_mp4([np.zeros((48, 64, 3), np.float32)], tmp_path / "float.mp4", fps=25)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sub"]  # failed videos leave nothing


def test_writer_that_cannot_open(tmp_path, monkeypatch):
    class Closed:
        def __init__(self, *args):
            pass

        def isOpened(self):
            return False

        def release(self):
            pass

    monkeypatch.setattr(cv2, "VideoWriter", Closed)
    with pytest.raises(DemoBotError, match="cannot open"):
        write_mp4([np.zeros((8, 8, 3), np.uint8)], tmp_path / "v.mp4", fps=5)
    assert not list(tmp_path.iterdir())
    assert video.GL_HINT  # the hint text is public for callers that skip the video
