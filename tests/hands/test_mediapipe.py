"""MediaPipe Hands really runs on the synthetic demo's frames (it finds its skin-coloured hands)."""
import numpy as np
import pytest

pytest.importorskip("mediapipe", reason="scripts/install.sh installs mediapipe 0.10.21")


def test_mediapipe_finds_both_hands_with_the_right_handedness_and_lifts_them(sync_demo):
    from demobot.hands.mediapipe_hands import MediaPipeHands

    gt = sync_demo.ground_truth()
    est = MediaPipeHands()
    tracks = est.estimate(sync_demo)
    assert set(tracks) == {"left", "right"}
    T_cw = np.linalg.inv(sync_demo.camera.T_world_cam)
    for side, tr in tracks.items():
        found = tr.valid
        assert found[:8].all() and found.sum() >= 10, found  # both hands open in the air at the start
        err2d = np.linalg.norm(tr.joints2d[found] - gt[f"{side}_joints2d"][found], axis=-1)
        assert np.median(err2d) < 12, np.median(err2d)  # px; a swapped handedness would be ~200 px off
        # 3D: the depth-lifted, MANO-fitted fingertips against the truth (measured: 5-15 mm; MediaPipe puts
        # the wrist of these stylised hands ~15 px lower than their skeleton does, so the wrist is ~5 cm off)
        import torch

        from demobot.hands.mano import OpenSkeleton

        f64 = dict(dtype=torch.float64)
        with torch.no_grad():
            kp = OpenSkeleton(side)(*(torch.as_tensor(getattr(tr, k)[found], **f64) for k in ("theta", "beta", "R", "t")))
        truth = gt[f"{side}_joints3d"][found] @ T_cw[:3, :3].T + T_cw[:3, 3]
        tips = [4, 8, 12, 16, 20]
        err = np.linalg.norm(kp.numpy()[:, tips] - truth[:, tips], axis=-1)
        assert np.median(err) < 0.025, np.median(err, 0)
