"""The process report's figure of the retargeted Allegro hands beside the human hands."""
import cv2
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from demobot.pipeline.retarget_figure import allegro_model, allegro_skeleton, pick_frames, write_retarget_figure
from demobot.retarget.hand_ik import FingertipIK


@pytest.mark.parametrize("hand", ["allegro_left", "allegro_right"])
def test_skeleton_tips_and_links_are_the_pinocchio_frames(hand):
    pin, model = allegro_model(hand)
    data = model.createData()
    rng = np.random.default_rng(0)
    lo, hi = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    q_hand = lo + rng.random(16) * (hi - lo)
    base = np.eye(4)
    base[:3, :3], base[:3, 3] = Rotation.from_rotvec(rng.normal(size=3)).as_matrix(), rng.normal(size=3)
    P, bones, tips = allegro_skeleton(pin, model, data, q_hand, base)

    ref = model.createData()  # independent FK with the retargeter's configuration layout
    pin.framesForwardKinematics(model, ref, np.concatenate([pin.SE3ToXYZQUAT(pin.SE3(base[:3, :3], base[:3, 3])), q_hand]))
    for k, name in zip(tips, ("link_15.0_tip", "link_3.0_tip", "link_7.0_tip", "link_11.0_tip")):  # thumb, index, middle, ring
        assert np.allclose(P[k], ref.oMf[model.getFrameId(name)].translation, atol=1e-12)
    assert np.allclose(P[1], base[:3, 3], atol=1e-12)  # palm_link is the retargeter's base frame
    assert np.allclose(P[0], base[:3, :3] @ [0, 0, -0.095] + base[:3, 3], atol=1e-12)
    assert len(P) == 2 + 4 * 5 and len(bones) == len(P) - 1  # a tree: wrist, palm, 4 fingers x (4 links + tip)
    lengths = np.linalg.norm(P[[a for a, _ in bones]] - P[[b for _, b in bones]], axis=1)
    assert (lengths < 0.15).all()


def test_figure_of_retargeted_keyframes(sync_demo, tmp_path):
    frames = pick_frames(sync_demo)
    assert 3 <= len(frames) <= 4 and all(0 <= f < sync_demo.num_frames for f in frames)
    gt = sync_demo.ground_truth()
    joints, arrays, report = {}, {}, {"robots": {}}
    for side in ("left", "right"):
        X = gt[f"{side}_joints3d"][frames]
        m = FingertipIK(iters=30).retarget(X, f"allegro_{side}")
        joints[side] = X
        arrays.update({f"hand_q_{side}": m.q, f"hand_base_{side}": m.base, f"hand_tip_err_{side}": m.tip_err})
        report["robots"][side] = {"scale": m.scale}
    path = tmp_path / "retarget_figure.png"
    robots = [("left", "allegro_left"), ("right", "allegro_right")]
    assert write_retarget_figure(path, robots, joints, arrays, report, list(range(len(frames))))
    img = cv2.imread(str(path))
    assert path.stat().st_size > 20_000 and img.shape[0] > 300 and img.shape[1] > 4 * 150
    assert img.std() > 10  # drawn, not blank
    assert not write_retarget_figure(tmp_path / "none.png", robots, joints, {}, report, [0])  # nothing to draw
    assert not (tmp_path / "none.png").exists()
