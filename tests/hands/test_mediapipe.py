"""MediaPipe Hands really runs on the synthetic demo's frames (it finds its skin-coloured hands)."""
import numpy as np
import pytest

pytest.importorskip("mediapipe", reason="scripts/install.sh installs mediapipe 0.10.21")


@pytest.fixture(scope="module")
def tab_demo(builtin, tmp_path_factory):
    """The short sync demo with session 11's base (a 5 x 18 x 5 cm tab held pitched 30 deg down).

    With the current base (a post on a low bar, held with level fingers) MediaPipe keeps the left hand in
    frame 0 only, then follows something 100-250 px away (median 148 px, session 12): this test is about
    the estimator, so it runs on the scene it was measured on; the pipeline's default is `synthetic`."""
    from demobot.tasks.registry import TASK
    from tests.conftest import short_demo, task_config

    cfg = task_config("sync")
    cfg["objects"][0]["params"].pop("post")
    cfg["objects"][0]["params"]["tab"] = [0.05, 0.18, 0.05]
    cfg["demo"]["grasps"]["base"] = {"fingers": [0.87, 0, -0.5], "palm": [-0.5, 0, -0.87], "point": [0.0, 0.16, 0.04]}
    return short_demo(TASK.build(cfg), tmp_path_factory.mktemp("d") / "sync")


def test_mediapipe_finds_both_hands_with_the_right_handedness_and_lifts_them(tab_demo):
    from demobot.hands.mediapipe_hands import MediaPipeHands

    sync_demo = tab_demo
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
