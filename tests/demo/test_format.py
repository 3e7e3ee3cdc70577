import json
import shutil

import numpy as np
import pytest
import trimesh

from demobot.demo.format import Camera, DemoError, Keyframe, open_demo, write_demo


def _camera():
    K = np.array([[600.0, 0, 32], [0, 600.0, 24], [0, 0, 1]])
    return Camera(K=K, width=64, height=48, depth_scale=0.001, T_world_cam=np.eye(4))


@pytest.fixture
def demo_dir(tmp_path):
    rgb = [np.full((48, 64, 3), i * 20, np.uint8) for i in range(4)]
    depth = [np.full((48, 64), 0.8 + 0.01 * i) for i in range(4)]
    return write_demo(tmp_path / "d", task="sync", fps=30, camera=_camera(),
                      keyframes=[Keyframe(1, "grasp"), Keyframe(3, "lift")],
                      objects={"peg": trimesh.creation.cylinder(0.01, 0.1)}, rgb_frames=rgb, depth_frames=depth,
                      source="test", ground_truth={"x": np.arange(4)})


def test_round_trip(demo_dir):
    d = open_demo(demo_dir)
    assert d.num_frames == 4 and [k.label for k in d.keyframes] == ["grasp", "lift"]
    assert d.rgb(2).shape == (48, 64, 3) and int(d.rgb(2)[0, 0, 0]) == 40
    assert d.depth(3)[0, 0] == pytest.approx(0.83, abs=1e-6) and d.depth_raw(3).dtype == np.uint16
    assert d.mesh("peg").extents.max() == pytest.approx(0.1)
    assert d.ground_truth()["x"].tolist() == [0, 1, 2, 3]


def _edit(demo_dir, fn):
    meta = json.loads((demo_dir / "demo.json").read_text())
    fn(meta)
    (demo_dir / "demo.json").write_text(json.dumps(meta))


@pytest.mark.parametrize("edit, msg", [
    (lambda m: m["camera"].pop("K"), "missing field 'K'"),
    (lambda m: m["camera"].__setitem__("K", [[float("nan")] * 3] * 3), "camera.K: has non-finite entries"),
    (lambda m: m["camera"].__setitem__("depth_scale", 1.0), "camera.depth_scale"),
    (lambda m: m["camera"].__setitem__("width", 640), "is 64x48, camera.width/height say 640x48"),
    (lambda m: m.__setitem__("keyframes", [{"frame": 3, "label": "a"}, {"frame": 1, "label": "b"}]), "strictly increasing"),
    (lambda m: m.__setitem__("keyframes", [{"frame": 9, "label": "a"}]), "outside frames 0..3"),
    (lambda m: m.__setitem__("num_frames", 5), "1 of 5 colour frames missing, first 000004.png"),
    (lambda m: m["camera"].__setitem__("T_world_cam", (2 * np.eye(4)).tolist()), "not a rigid transform"),
])
def test_bad_metadata_names_file_and_field(demo_dir, edit, msg):
    _edit(demo_dir, edit)
    with pytest.raises(DemoError, match=msg.replace("(", r"\(").replace(")", r"\)").replace(".", r"\.")):
        open_demo(demo_dir)


def test_missing_frames_wrong_unit_and_broken_mesh(demo_dir):
    (demo_dir / "depth" / "000002.png").unlink()
    with pytest.raises(DemoError, match="1 of 4 depth frames missing, first 000002.png"):
        open_demo(demo_dir)
    shutil.copy(demo_dir / "depth" / "000001.png", demo_dir / "depth" / "000002.png")
    _edit(demo_dir, lambda m: m["camera"].__setitem__("depth_scale", 0.0001))  # 0.1 mm units: median 0.08 m
    with pytest.raises(DemoError, match="wrong depth unit"):
        open_demo(demo_dir)
    _edit(demo_dir, lambda m: m["camera"].__setitem__("depth_scale", 0.001))
    (demo_dir / "meshes" / "peg.obj").write_text("garbage\n")
    with pytest.raises(DemoError, match="peg.obj: mesh"):
        open_demo(demo_dir)


def test_write_is_atomic(tmp_path):
    def frames():
        yield np.zeros((48, 64, 3), np.uint8)
        raise RuntimeError("renderer died")

    with pytest.raises(RuntimeError):
        write_demo(tmp_path / "d", task="sync", fps=30, camera=_camera(), keyframes=[], objects={},
                   rgb_frames=frames(), depth_frames=[np.ones((48, 64))] * 2, source="test")
    assert not (tmp_path / "d").exists() and not list(tmp_path.iterdir())
