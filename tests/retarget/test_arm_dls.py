import numpy as np
import pinocchio as pin

from demobot.retarget.arm_dls import DampedLeastSquaresIK, IKRobot
from demobot.robots.urdf import compose_chain


def test_dls_reaches_poses_generated_by_forward_kinematics():
    urdf, names = compose_chain("panda", "allegro_right")
    model = pin.buildModelFromXML(urdf)
    data = model.createData()
    fid = model.getFrameId(names.palm)
    T_world_base = np.eye(4)
    T_world_base[:3, 3] = [-0.55, -0.3, 0.75]
    rng = np.random.default_rng(0)
    home = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    targets = []
    q = pin.neutral(model)
    for k in range(5):  # a smooth path near home, as a demonstration gives
        q[:7] = home + 0.15 * np.sin(0.5 * k + np.arange(7)) + 0.02 * rng.standard_normal(7)
        pin.framesForwardKinematics(model, data, q)
        targets.append(T_world_base @ data.oMf[fid].homogeneous)
    ik = DampedLeastSquaresIK(max_iters=200)
    motion = ik.solve(IKRobot("panda", "allegro_right", T_world_base), np.array(targets))
    assert motion.q.shape == (5, 7)
    assert motion.reachable.all(), (motion.pos_err, motion.rot_err)
    assert motion.pos_err.max() < 1e-4 and motion.rot_err.max() < 1e-3


def test_unreachable_targets_are_reported():
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 0.75]
    motion = DampedLeastSquaresIK(max_iters=30).solve(IKRobot("panda", "allegro_left", np.eye(4)), far[None])
    assert not motion.reachable[0] and motion.pos_err[0] > 1.0
