"""Retargeting the synthetic person's true hand joints onto the Allegro hands (eq. 2)."""
import numpy as np
import pinocchio as pin
import pytest

from demobot.retarget.hand_ik import FingertipIK


@pytest.mark.parametrize("side", ["left", "right"])
def test_retargeted_fingertips_follow_the_scaled_human_fingertips(sync_demo, side):
    gt = sync_demo.ground_truth()
    m = FingertipIK().retarget(gt[f"{side}_joints3d"], f"allegro_{side}")
    T = sync_demo.num_frames
    assert m.q.shape == (T, 16) and m.base.shape == (T, 4, 4)
    assert 1.1 < m.scale < 1.5  # Allegro is about 30 % larger than an adult hand
    mean = m.tip_err.mean(0)  # thumb, index, middle, ring
    # measured on this demo: index/middle/ring 1-5 mm; Allegro's thumb cannot oppose as a person's does: 9-15 mm
    assert (mean[1:] < 0.010).all(), mean
    assert mean[0] < 0.020, mean
    assert np.allclose(m.base[:, :3, :3] @ m.base[:, :3, :3].transpose(0, 2, 1), np.eye(3), atol=1e-9)


def test_joint_limits_hold(sync_demo):
    import xml.etree.ElementTree as ET

    from demobot.robots.urdf import load_urdf

    gt = sync_demo.ground_truth()
    m = FingertipIK(iters=20).retarget(gt["right_joints3d"][:10], "allegro_right")
    model = pin.buildModelFromXML(ET.tostring(load_urdf("allegro_right"), encoding="unicode"))
    assert (m.q >= model.lowerPositionLimit - 1e-12).all() and (m.q <= model.upperPositionLimit + 1e-12).all()
