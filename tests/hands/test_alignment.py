"""Synthetic estimator -> alignment (eq. 1) on a short sync demo: the 3D joint error falls below 10 mm."""
import numpy as np
import pytest
import torch

from demobot.hands.alignment import align_hand, depth_at_joints
from demobot.hands.keypoints import palm_turn_rate
from demobot.hands.mano import OpenSkeleton
from demobot.hands.synthetic import SyntheticHandEstimator


def _joints_world(track, layer, T_wc):
    f64 = dict(dtype=torch.float64)
    with torch.no_grad():
        X = layer(*(torch.as_tensor(getattr(track, k), **f64) for k in ("theta", "beta", "R", "t"))).numpy()
    return X @ T_wc[:3, :3].T + T_wc[:3, 3]


def test_synthetic_estimator_states_its_error_model(sync_demo):
    tracks = SyntheticHandEstimator(focal_scale=1.25, seed=1).estimate(sync_demo)
    assert set(tracks) == {"left", "right"}
    tr = tracks["right"]
    assert np.allclose(tr.K_hat[:, 0, 0], 1.25 * sync_demo.camera.K[0, 0])
    assert "test instrument" in tr.info["estimator"]
    gt = sync_demo.ground_truth()
    assert abs(np.median(tr.joints2d - gt["right_joints2d"])) < 0.5  # unbiased 2D noise


@pytest.mark.parametrize("side", ["left", "right"])
def test_alignment_lowers_the_3d_joint_error_below_10mm(sync_demo, side):
    gt = sync_demo.ground_truth()
    track = SyntheticHandEstimator(seed=0).estimate(sync_demo)[side]
    layer, T_wc = OpenSkeleton(side), sync_demo.camera.T_world_cam
    before = np.linalg.norm(_joints_world(track, layer, T_wc) - gt[f"{side}_joints3d"], axis=-1)[track.valid].mean()
    res = align_hand(track, layer, sync_demo.camera.K, T_wc, depth=depth_at_joints(sync_demo, track))
    after = np.linalg.norm(res.joints3d - gt[f"{side}_joints3d"], axis=-1)
    assert before > 0.1  # a 25 % focal error puts the estimator's hand ~20 cm off in depth
    assert after[track.valid].mean() < 0.010, after[track.valid].mean()
    assert res.track.frame == "world" and res.reprojection_px < 3.0
    assert res.interpolated.tolist() == (~track.valid).tolist()


def test_alignment_smooths_the_wrist_orientation_not_only_its_correction(sync_demo):
    """The estimator's orientation noise (0.05 rad per frame) is smoothed away: the aligned palm turns at the
    person's rate. Smoothing only the correction to the estimate kept all of its noise (1.3-1.6 rad/s of jitter
    where the person's hand turns at 0.0-0.3)."""
    gt = sync_demo.ground_truth()
    track = SyntheticHandEstimator(seed=0).estimate(sync_demo)["left"]
    layer, T_wc = OpenSkeleton("left"), sync_demo.camera.T_world_cam
    res = align_hand(track, layer, sync_demo.camera.K, T_wc, depth=depth_at_joints(sync_demo, track))
    jitter = np.abs(palm_turn_rate(res.joints3d, sync_demo.fps) - palm_turn_rate(gt["left_joints3d"], sync_demo.fps))
    assert np.median(jitter) < 0.5, np.median(jitter)
