import time

import numpy as np
import pytest
import trimesh

rs = pytest.importorskip("pyrealsense2")

from demobot.demo.format import open_demo  # noqa: E402
from demobot.demo.realsense_import import RealSenseImportError, import_realsense, main  # noqa: E402

W, H, FX, FY, CX, CY = 64, 48, 60.0, 61.0, 32.0, 24.0


def _intrinsics():
    i = rs.intrinsics()
    i.width, i.height, i.fx, i.fy, i.ppx, i.ppy = W, H, FX, FY, CX, CY
    i.model, i.coeffs = rs.distortion.none, [0.0] * 5
    return i


def _stream(sensor, kind, uid, fmt, bpp):
    s = rs.video_stream()
    s.type, s.index, s.uid, s.width, s.height, s.fps, s.bpp, s.fmt = kind, 0, uid, W, H, 30, bpp, fmt
    s.intrinsics = _intrinsics()
    return sensor.add_video_stream(s).as_video_stream_profile()


def _record(tmp_path, n=5, frame_numbers=None, depth=True):
    """A tiny recording made with a software device: colour i*10, depth 500 + 100 i millimetres in frame i."""
    path = tmp_path / "rec.bag"
    dev = rs.software_device()
    cs = dev.add_sensor("Color")
    cprof = _stream(cs, rs.stream.color, 0, rs.format.rgb8, 3)
    sensors = [(cs, cprof, 3)]
    if depth:
        ds = dev.add_sensor("Depth")
        dprof = _stream(ds, rs.stream.depth, 1, rs.format.z16, 2)
        ds.add_read_only_option(rs.option.depth_units, 0.001)
        ext = rs.extrinsics()
        ext.rotation, ext.translation = [1, 0, 0, 0, 1, 0, 0, 0, 1], [0, 0, 0]
        dprof.register_extrinsics_to(cprof, ext)
        sensors.append((ds, dprof, 2))
    try:
        recorder = rs.recorder(str(path), dev)
    except RuntimeError as e:  # SDK versions that write ROS 2 bags want .db3
        if "db3" not in str(e):
            raise
        path = path.with_suffix(".db3")
        recorder = rs.recorder(str(path), dev)
    for sensor, prof, _ in sensors:
        sensor.open(prof)
        sensor.start(lambda f: None)
    keep = []
    for i, number in enumerate(frame_numbers or range(n)):
        img = np.full((H, W, 3), i * 10, np.uint8)
        img[0, 0] = (200, 100, 50)  # channel order check
        arrays = [img, np.full((H, W), 500 + 100 * i, np.uint16)]
        keep += arrays
        for (sensor, prof, bpp), arr in zip(sensors, arrays):
            f = rs.software_video_frame()
            f.pixels, f.bpp, f.stride = arr, bpp, W * bpp
            f.timestamp, f.domain, f.frame_number, f.profile = i * 1000 / 30, rs.timestamp_domain.hardware_clock, \
                number, prof
            if bpp == 2:
                f.depth_units = 0.001
            sensor.on_video_frame(f)
        time.sleep(0.02)
    for sensor, _, _ in sensors:
        sensor.stop()
        sensor.close()
    del recorder  # flushes and closes the file
    return path


@pytest.fixture
def mesh(tmp_path):
    path = tmp_path / "peg.obj"
    trimesh.creation.cylinder(0.01, 0.1).export(path)
    return path


def test_import(tmp_path, mesh):
    bag = _record(tmp_path)
    T = np.eye(4)
    T[:3, 3] = [0.1, 0.2, 0.9]
    out = import_realsense(bag, tmp_path / "demo", "1:grasp,3:lift", {"peg": mesh}, T_world_cam=T)
    d = open_demo(out)
    n = d.num_frames
    assert n >= 4  # some SDK versions skip the first frame of a ROS 1 bag
    np.testing.assert_allclose(d.camera.K, [[FX, 0, CX], [0, FY, CY], [0, 0, 1]], atol=1e-4)
    assert (d.camera.width, d.camera.height) == (W, H)
    assert d.camera.depth_scale == pytest.approx(0.001)
    np.testing.assert_allclose(d.camera.T_world_cam, T)
    assert d.fps == pytest.approx(30.0, rel=1e-3)
    assert [(k.frame, k.label) for k in d.keyframes] == [(1, "grasp"), (3, "lift")]
    assert d.mesh("peg").extents.max() == pytest.approx(0.1)
    first = 5 - n  # index in the recording of the demo's frame 0
    for i in range(n):
        rgb, depth = d.rgb(i), d.depth(i)
        assert tuple(rgb[0, 0]) == (200, 100, 50) and int(rgb[5, 5, 0]) == (first + i) * 10
        valid = depth[depth > 0]
        assert valid.size > 0.9 * depth.size  # rs.align may leave a few holes at the borders
        np.testing.assert_allclose(valid, 0.5 + 0.1 * (first + i), atol=1e-6)


def test_max_frames_and_cli(tmp_path, mesh, capsys):
    bag = _record(tmp_path)
    assert main([str(bag), str(tmp_path / "demo"), "--keyframes", "0:grasp", "--mesh", f"peg={mesh}",
                 "--max-frames", "3"]) == 0
    assert open_demo(tmp_path / "demo").num_frames == 3
    assert main([str(bag), str(tmp_path / "demo2"), "--keyframes", "7:grasp", "--mesh", f"peg={mesh}"]) == 1
    assert "keyframes [7] outside" in capsys.readouterr().err
    assert not (tmp_path / "demo2").exists()


def test_errors(tmp_path, mesh):
    junk = tmp_path / "junk.bag"
    junk.write_bytes(b"not a bag\n")
    with pytest.raises(RealSenseImportError, match="not a readable RealSense recording"):
        import_realsense(junk, tmp_path / "demo", "", {"peg": mesh})
    with pytest.raises(RealSenseImportError, match="no depth stream"):
        import_realsense(_record(tmp_path, depth=False), tmp_path / "demo", "", {"peg": mesh})
    with pytest.raises(RealSenseImportError, match="frames dropped"):
        import_realsense(_record(tmp_path, frame_numbers=[0, 1, 2, 5, 6]), tmp_path / "demo", "", {"peg": mesh})
    assert not (tmp_path / "demo").exists()
