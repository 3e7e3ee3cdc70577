"""wilor_import reads files in wilor_mini's predict() format, here written from the synthetic ground truth."""
import pickle
import shutil

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from demobot.demo.format import DemoError, open_demo
from demobot.hands.wilor_import import WiLoRImport


def _write_wilor(demo, folder, skip=(), focal=2000.0):
    gt = demo.ground_truth()
    T_cw = np.linalg.inv(demo.camera.T_world_cam)
    folder.mkdir()
    for i in range(demo.num_frames):
        if i in skip:
            continue
        hands = []
        for side in ("left", "right"):
            R = T_cw[:3, :3] @ gt[f"{side}_R"][i]
            t = T_cw[:3, :3] @ gt[f"{side}_t"][i] + T_cw[:3, 3]
            hands.append({"hand_bbox": [0, 0, 50, 50], "is_right": float(side == "right"), "wilor_preds": {
                "global_orient": Rotation.from_matrix(R).as_rotvec()[None, None],
                "hand_pose": gt[f"{side}_theta"][i].reshape(1, 15, 3), "betas": np.zeros((1, 10)),
                "pred_cam_t_full": t[None], "scaled_focal_length": focal,
                "pred_keypoints_2d": gt[f"{side}_joints2d"][i][None]}})
        (folder / f"{i:06d}.pkl").write_bytes(pickle.dumps(hands))


def test_import_recovers_the_written_parameters_and_flags_missed_frames(sync_demo, tmp_path):
    root = tmp_path / "d"
    shutil.copytree(sync_demo.root, root)
    demo = open_demo(root)
    _write_wilor(demo, root / "wilor", skip={3, 4})
    tracks = WiLoRImport().estimate(demo)
    gt = demo.ground_truth()
    T_cw = np.linalg.inv(demo.camera.T_world_cam)
    for side, tr in tracks.items():
        assert tr.valid.tolist().count(False) == 2 and not tr.valid[3] and not tr.valid[4]
        ok = tr.valid
        assert np.allclose(tr.theta[ok], gt[f"{side}_theta"][ok])
        assert np.allclose(tr.R[ok], T_cw[:3, :3] @ gt[f"{side}_R"][ok], atol=1e-9)
        assert np.allclose(tr.K_hat[ok][:, 0, 0], 2000.0) and np.allclose(tr.K_hat[ok][:, 0, 2], demo.camera.width / 2)
        assert np.allclose(tr.joints2d[ok], gt[f"{side}_joints2d"][ok])


def test_bad_wilor_files_are_named(sync_demo, tmp_path):
    root = tmp_path / "d"
    shutil.copytree(sync_demo.root, root)
    demo = open_demo(root)
    with pytest.raises(DemoError, match="WiLoR output folder not found"):
        WiLoRImport().estimate(demo)
    (root / "wilor").mkdir()
    (root / "wilor" / "000000.pkl").write_bytes(pickle.dumps([{"is_right": 1.0, "wilor_preds": {"hand_pose": np.zeros(3)}}]))
    with pytest.raises(DemoError, match=r"000000.pkl: wilor_preds has no 'scaled_focal_length'"):
        WiLoRImport().estimate(demo)
