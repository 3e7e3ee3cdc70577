"""arm_ik=dls_collision: reaches FK poses, starts nearest home, steps at most max_frame_step, and keeps the
arms clear of each other and of the table where the old per-arm IK drives them into collision."""
import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from demobot.retarget.arm_collision import CollisionAwareIK
from demobot.retarget.arm_dls import DampedLeastSquaresIK, IKRobot, arm_model
from demobot.retarget.collision import SceneCollider, collision_report

HOME = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])


def _palm_pose(robot: IKRobot, q) -> np.ndarray:
    pin, model, fid, _ = arm_model(robot)
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.asarray(q, float))
    return robot.T_world_base @ data.oMf[fid].homogeneous


def _single_robot() -> IKRobot:
    T = np.eye(4)
    T[:3, 3] = [-0.55, -0.3, 0.75]
    return IKRobot("panda", "allegro_right", T)


def test_reaches_fk_poses_from_the_solution_nearest_home():
    robot = _single_robot()
    rng = np.random.default_rng(0)
    qs = [HOME + 0.15 * np.sin(0.5 * k + np.arange(7)) + 0.02 * rng.standard_normal(7) for k in range(5)]
    motion = CollisionAwareIK().solve(robot, np.array([_palm_pose(robot, q) for q in qs]), q_init=HOME)
    assert motion.q.shape == (5, 7) and motion.reachable.all()
    assert motion.pos_err.max() < 1e-4 and motion.rot_err.max() < 1e-3  # no ~1 mm bias from the posture pull
    assert np.linalg.norm(motion.q[0] - HOME) <= np.linalg.norm(qs[0] - HOME) + 0.05


def test_a_far_first_frame_is_solved_on_the_branch_nearest_home():
    # the palm turned ~150 deg from home's, as the tiny demos' first frames are: dls's restarts may land on
    # any branch; dls_collision keeps the one nearest home
    robot = _single_robot()
    q_far = HOME + np.array([0.3, 0.3, -0.2, 0.2, -2.4, 0.2, -1.2])
    target = _palm_pose(robot, q_far)[None]
    motion = CollisionAwareIK().solve(robot, target, q_init=HOME)
    assert motion.reachable[0]
    assert np.linalg.norm(motion.q[0] - HOME) <= np.linalg.norm(q_far - HOME) + 0.05


def test_joint_steps_stay_within_the_limit_when_the_target_jumps():
    robot = _single_robot()
    near, far = HOME + 0.1, HOME + np.array([0.8, 0.4, -0.6, 0.5, 0.9, -0.4, 1.0])
    targets = np.array([_palm_pose(robot, near)] * 2 + [_palm_pose(robot, far)] * 8)
    ik = CollisionAwareIK(max_frame_step=0.2)
    motion = ik.solve(robot, targets, q_init=HOME)
    assert np.abs(np.diff(motion.q, axis=0)).max() <= 0.2 + 1e-9
    assert not motion.reachable[2] and motion.tradeoff[2]  # reachable, but not in one step
    assert motion.reachable[-1]  # it gets there, one box per frame


def _scene_robots(scene) -> list[IKRobot]:
    m, d = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_kinematics(m, d)
    out = []
    for r in scene.info.robots:
        T = np.eye(4)
        T[:3, :3] = Rotation.from_quat(d.xquat[r.base_body][[1, 2, 3, 0]]).as_matrix()
        T[:3, 3] = d.xpos[r.base_body]
        out.append(IKRobot(r.arm, r.hand, T, name=r.name))
    return out


def _palm_path(robots, ys, z, x=-0.15) -> list[np.ndarray]:
    """Per robot a path of palm poses at home's palm orientation through (x, +-y, z)."""
    out = []
    for side, robot in zip((1.0, -1.0), robots):
        P = np.tile(_palm_pose(robot, HOME), (len(ys), 1, 1))
        P[:, :3, 3] = np.stack([np.full(len(ys), x), side * np.asarray(ys), np.full(len(ys), z)], 1)
        out.append(P)
    return out


def _solve_both(ik, scene, robots, paths):
    info = scene.info
    q = np.tile(info.home_qpos[info.actuator_qpos_adr], (len(paths[0]), 1))
    if hasattr(ik, "solve_scene"):
        motions = ik.solve_scene(scene, robots, paths, q)
    else:
        motions = [ik.solve(r, P, q_init=HOME) for r, P in zip(robots, paths)]
    for r, am in zip(info.robots, motions):
        q[:, r.actuator_ids[:r.n_arm]] = am.q
    return motions, collision_report(scene, q)


def test_arms_that_the_old_ik_drives_into_each_other_are_kept_clear(sync_scene):
    robots = _scene_robots(sync_scene)
    paths = _palm_path(robots, np.linspace(0.3, 0.04, 8), z=1.05)  # the palms close in until the wrists meet
    _, old = _solve_both(DampedLeastSquaresIK(max_iters=200, tol_pos=1e-3, tol_rot=5e-3), sync_scene, robots, paths)
    assert old["left"]["max_penetration_mm"] > 20  # the case is a real one for the per-arm IK
    motions, new = _solve_both(CollisionAwareIK(), sync_scene, robots, paths)
    assert all(v["max_penetration_mm"] == 0 for v in new.values()), new
    for am in motions:
        assert am.reachable[:4].all() and am.pos_err[:4].max() < 1e-3  # far apart: exact, as before
        assert (am.reachable | am.tradeoff).all()  # close: the pose gave way, and says so
        assert am.tradeoff[-1] and am.pos_err[-1] < 0.1


def test_fingers_that_the_old_ik_pushes_into_the_table_are_kept_above_it(sync_scene):
    robots = _scene_robots(sync_scene)
    paths = _palm_path(robots, np.full(4, 0.3), z=sync_scene.info.table_top + 0.11)  # fingers hang below
    _, old = _solve_both(DampedLeastSquaresIK(max_iters=200, tol_pos=1e-3, tol_rot=5e-3), sync_scene, robots, paths)
    assert old["left"]["max_penetration_mm"] > 10
    motions, new = _solve_both(CollisionAwareIK(), sync_scene, robots, paths)
    assert all(v["max_penetration_mm"] == 0 for v in new.values()), new
    assert all(am.tradeoff.all() and am.pos_err.max() < 0.08 for am in motions)


def test_contact_distance_jacobian_matches_finite_differences(sync_scene):
    info = sync_scene.info
    col = SceneCollider(sync_scene, [r.name for r in info.robots], activation=0.1)
    col.set_posture(None)
    # the arms turned towards each other, so that their wrists are near
    q = [np.array([-0.6, 0.3, 0.0, -2.0, 0.0, 1.8, 0.8]), np.array([0.6, 0.3, 0.0, -2.0, 0.0, 1.8, 0.8])]
    c = col.query(q)
    assert len(c.dist) and (c.robots >= 0).any(1).all()
    k = int(np.argmin(c.dist))
    eps = 1e-6
    for j in range(14):
        dq = np.zeros(14)
        dq[j] = eps
        c2 = col.query([q[0] + dq[:7], q[1] + dq[7:]], jacobian=False)
        d2 = c2.dist[(c2.geoms == c.geoms[k]).all(1)][0]
        assert (d2 - c.dist[k]) / eps == pytest.approx(c.A[k, j], abs=1e-3)
