"""Contact-preserving fingertip targets: the anchor law on a cube, and the retargeted Allegro on the demo."""
import numpy as np
import pytest
import trimesh
from scipy.spatial import cKDTree

from demobot.objects import make_object
from demobot.retarget.contact_anchors import _surface, tip_anchors
from demobot.retarget.hand_ik import FingertipIK


def test_anchor_weight_and_point_on_a_cube():
    cube = trimesh.creation.box((0.1, 0.1, 0.1))  # faces at +-0.05
    pose = np.eye(4)[None].repeat(1, 0)
    pose[0, :3, 3] = [1.0, 2.0, 0.5]  # the cube elsewhere in the world: anchors come back in world
    tips = np.array([[[1.055, 2.0, 0.5], [1.0, 2.07, 0.5], [1.0, 2.0, 0.6]]])  # 5 mm, 2 cm, 5 cm off a face
    w, anchor = tip_anchors(tips, {"cube": (cube, pose)}, near=0.01, far=0.03, offset=0.01)
    assert np.allclose(w, [[1.0, 0.5, 0.0]], atol=0.06)  # 1 mm surface sampling
    assert np.allclose(anchor[0, 0], [1.06, 2.0, 0.5], atol=2e-3)  # the face point, 1 cm out along +x
    assert np.allclose(anchor[0, 1], [1.0, 2.06, 0.5], atol=2e-3)
    with pytest.raises(ValueError, match="near < far"):
        tip_anchors(tips, {"cube": (cube, pose)}, near=0.03, far=0.01)


def _surface_dist(mesh, poses, pts):
    surface, _ = _surface(mesh)
    local = np.einsum("tji,tfj->tfi", poses[:, :3, :3], pts - poses[:, None, :3, 3])
    return cKDTree(surface).query(local.reshape(-1, 3))[0].reshape(pts.shape[:2])


@pytest.mark.parametrize("side,obj", [("left", "base"), ("right", "peg")])
def test_the_robot_keeps_the_persons_fingertip_contacts(sync_demo, sync_task, side, obj):
    gt = sync_demo.ground_truth()
    o = next(p for p in sync_task.objects if p.name == obj)
    mesh, poses = make_object(o.name, o.shape, **o.params).visual, gt[f"object_{obj}"]
    contact = {"near": 0.015, "far": 0.035, "offset": 0.010}  # conf/retargeter/fingertip_ik.yaml
    on = FingertipIK(contact=contact).retarget(gt[f"{side}_joints3d"], f"allegro_{side}", objects={obj: (mesh, poses)})
    off = FingertipIK().retarget(gt[f"{side}_joints3d"], f"allegro_{side}")
    # measured: the person's thumb keypoint comes within 13 mm (base) / 9 mm (peg), the index 3 / 1.5 mm
    touching = on.contact_weight > 0.5  # [T, 4]
    assert touching[:, 0].sum() >= 5 and touching[:, 1].sum() >= 5
    d_on, d_off = _surface_dist(mesh, poses, on.tips), _surface_dist(mesh, poses, off.tips)
    # the tip frames sit `offset` out from the surface where anchored (the fingertip sphere's centre)
    assert np.median(d_on[touching]) < 0.02, np.median(d_on[touching])
    assert np.median(d_on[touching]) < 0.5 * np.median(d_off[touching]), (np.median(d_on[touching]),
                                                                           np.median(d_off[touching]))
    assert (on.contact_weight == 0).any(0).all()  # free-space frames keep the scaled targets


def test_no_fingertip_target_below_the_table(sync_demo, sync_task):
    """Anchors by an object's bottom edge, and Allegro's far-out scaled ring finger, stay above the floor."""
    cube = trimesh.creation.box((0.1, 0.1, 0.1))
    pose = np.eye(4)[None]
    pose[0, 2, 3] = 0.05  # resting on a floor at z = 0
    w, anchor = tip_anchors(np.array([[[0.0, 0.0, -0.005]]]), {"cube": (cube, pose)}, offset=0.01, floor=0.0)
    assert w[0, 0] == 1.0 and anchor[0, 0, 2] >= 0.01 - 1e-9  # nearest the bottom face, yet 1 cm above the floor
    gt = sync_demo.ground_truth()
    X = gt["left_joints3d"]
    free = FingertipIK().retarget(X, "allegro_left")
    floor = float(free.tips[..., 2].min()) + 0.03  # 3 cm above the lowest the robot's fingertips went
    held = FingertipIK(contact={"near": 0.015, "far": 0.035, "offset": 0.01}).retarget(X, "allegro_left", floor=floor)
    # the targets are clamped to floor + 1 cm (4 cm above the lowest tip); the hand, whose palm follows the
    # person's wrist, gets the lowest fingertip 1.7 cm of the way up (measured), the rest is tip error
    low_free, low_held = float(free.tips[..., 2].min()), float(held.tips[..., 2].min())
    assert low_held > low_free + 0.01, (low_free, low_held)
