import shutil

import cv2
import numpy as np
import pytest

from demobot.demo.format import DemoError, open_demo
from demobot.objects.foundationpose_import import FoundationPoseImport
from demobot.objects.icp import DepthICP


def _errors(demo, tracks):
    gt = demo.ground_truth()
    T_wc = demo.camera.T_world_cam
    return {n: np.linalg.norm((T_wc @ t.poses)[:, :3, 3] - gt[f"object_{n}"][:, :3, 3], axis=1) for n, t in tracks.items()}


def _hands(demo):
    gt = demo.ground_truth()
    return np.stack([gt["left_joints3d"], gt["right_joints3d"]], 1)


def test_icp_tracks_both_objects_through_grasp_lift_and_insertion(sync_demo):
    gt = sync_demo.ground_truth()
    init = {n: gt[f"object_{n}"][0] for n in sync_demo.objects}
    init["peg"] = init["peg"].copy()
    init["peg"][:2, 3] += [0.01, -0.008]  # the task layout is only roughly where the object stands
    tracks = DepthICP().estimate(sync_demo, {"init_poses": init, "table_top": 0.75, "hand_joints": _hands(sync_demo)})
    err = _errors(sync_demo, tracks)
    # this short demo plays the task 5x faster than the default one: the base travels 0.26 m in 0.4 s while
    # the hand covers its tab, and ICP trails it by up to 25 mm there (the default demo: max 10.8 mm)
    for n in ("peg", "base"):
        assert tracks[n].valid.mean() > 0.9
        assert np.median(err[n]) < 0.006 and np.percentile(err[n], 90) < 0.015 and err[n].max() < 0.03, (
            n, np.median(err[n]), np.percentile(err[n], 90), err[n].max())


def test_icp_marks_lost_frames_and_recovers(sync_demo, tmp_path):
    demo_dir = tmp_path / "d"
    shutil.copytree(sync_demo.root, demo_dir)
    for f in (10, 11, 12):  # the depth camera drops three frames
        cv2.imwrite(str(demo_dir / "depth" / f"{f:06d}.png"), np.zeros((480, 640), np.uint16))
    demo = open_demo(demo_dir)
    gt = demo.ground_truth()
    tracks = DepthICP().estimate(demo, {"init_poses": {n: gt[f"object_{n}"][0] for n in demo.objects},
                                        "table_top": 0.75, "hand_joints": _hands(demo)})
    for n, t in tracks.items():
        # lost while blind, found right after (the peg may be lost again where fingers or the hole hide it)
        assert not t.valid[10:13].any() and t.valid[13:20].all() and t.valid[13:].mean() > 0.8
    assert np.median(_errors(demo, tracks)["peg"][14:]) < 0.006


def test_foundationpose_import_reads_ob_in_cam_and_flags_missing_frames(sync_demo, tmp_path):
    demo_dir = tmp_path / "d"
    shutil.copytree(sync_demo.root, demo_dir)
    gt = sync_demo.ground_truth()
    T_cw = np.linalg.inv(sync_demo.camera.T_world_cam)
    for n in sync_demo.objects:
        out = demo_dir / "foundationpose" / n / "ob_in_cam"
        out.mkdir(parents=True)
        for f in range(sync_demo.num_frames):
            if f != 5:
                np.savetxt(out / f"{f:06d}.txt", T_cw @ gt[f"object_{n}"][f])
    (demo_dir / "foundationpose" / "peg" / "ob_in_cam" / "000007.txt").write_text("1 2 3\n")
    tracks = FoundationPoseImport().estimate(open_demo(demo_dir))
    assert not tracks["peg"].valid[5] and not tracks["peg"].valid[7] and tracks["peg"].valid.sum() == sync_demo.num_frames - 2
    err = _errors(sync_demo, tracks)
    assert err["base"][tracks["base"].valid].max() < 1e-9
    shutil.rmtree(demo_dir / "foundationpose" / "base")
    with pytest.raises(DemoError, match="FoundationPose output for object 'base' not found"):
        FoundationPoseImport().estimate(open_demo(demo_dir))
