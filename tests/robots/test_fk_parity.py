"""pinocchio (on the composed URDF) and MuJoCo (the scene built from it) agree on the kinematics."""
import mujoco
import numpy as np
import pinocchio as pin
import pytest

from demobot.robots.urdf import compose_chain


def _parity(scene, robot_name: str, trials: int = 25) -> float:
    m, d = scene.model, mujoco.MjData(scene.model)
    r = scene.info.robot(robot_name)
    urdf, names = compose_chain(r.arm, r.hand)
    pm = pin.buildModelFromXML(urdf)
    pd = pm.createData()
    rng = np.random.default_rng(0)
    worst = 0.0
    jids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in r.joint_names]
    for _ in range(trials):
        d.qpos[:] = scene.info.home_qpos
        d.qpos[r.qpos_adr] = rng.uniform(m.jnt_range[jids, 0], m.jnt_range[jids, 1])
        mujoco.mj_kinematics(m, d)
        q = np.zeros(pm.nq)
        for k, j in enumerate(names.joints):
            q[pm.idx_qs[pm.getJointId(j)]] = d.qpos[r.qpos_adr[k]]
        pin.framesForwardKinematics(pm, pd, q)
        base = pin.XYZQUATToSE3(np.r_[d.xpos[r.base_body], d.xquat[r.base_body][[1, 2, 3, 0]]])
        for link, body in zip([names.flange] + names.fingertips, [r.flange_body, *r.fingertip_bodies]):
            p = (base * pd.oMf[pm.getFrameId(link)]).translation
            worst = max(worst, float(np.abs(p - d.xpos[body]).max()))
    return worst


@pytest.mark.parametrize("robot", ["left", "right"])
def test_bimanual_panda_allegro_fk_parity(sync_scene, robot):
    assert _parity(sync_scene, robot) < 1e-6


def test_ur3_allegro_fk_parity(single_scene):
    assert _parity(single_scene, "arm") < 1e-6
