import mujoco
import numpy as np
import pytest

from demobot.errors import ConfigError
from demobot.scene.builder import build_scene
from demobot.scene.scene import Scene
from demobot.scene.spec import SceneConfig


def test_bimanual_scene_sizes_and_actuators(sync_scene):
    m = sync_scene.model
    assert (m.nq, m.nv, m.nu) == (2 * 23 + 2 * 7, 2 * 23 + 2 * 6, 46)  # 2x(7 arm + 16 hand) + 2 free objects
    assert all(int(m.actuator_trntype[i]) == int(mujoco.mjtTrn.mjTRN_JOINT) for i in range(m.nu))
    assert np.allclose(m.actuator_gainprm[:, 0], 1.0)  # torque motors: the actuator plug-in computes PD


def test_robot_links_collide_through_primitives_only(sync_scene):
    m = sync_scene.model
    robot_bodies = set()
    for r in sync_scene.info.robots:
        robot_bodies |= {b for b in range(m.nbody) if m.body_rootid[b] == m.body_rootid[r.base_body]}
    colliding = [g for g in range(m.ngeom) if m.geom_bodyid[g] in robot_bodies and m.geom_contype[g]]
    assert colliding
    primitives = {int(t) for t in (mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_SPHERE)}
    assert {int(m.geom_type[g]) for g in colliding} <= primitives


def test_objects_collide_through_primitives_and_keep_their_exact_shape(sync_scene):
    from demobot.objects import make_object

    m = sync_scene.model
    primitives = {int(mujoco.mjtGeom.mjGEOM_BOX), int(mujoco.mjtGeom.mjGEOM_CYLINDER)}
    for o, placement in zip(sync_scene.info.objects, sync_scene.config.objects):
        geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] == o.body]
        colliding = [g for g in geoms if m.geom_contype[g] or m.geom_conaffinity[g]]
        visual = [g for g in geoms if g not in colliding]
        assert colliding and {int(m.geom_type[g]) for g in colliding} <= primitives, o.name
        assert [int(m.geom_type[g]) for g in visual] == [int(mujoco.mjtGeom.mjGEOM_MESH)] and m.geom_group[visual[0]] == 2
        # mass from the exact shape (round hole), not from the colliders (square opening)
        asset = make_object(placement.name, placement.shape, **placement.params)
        assert np.isclose(m.body_mass[o.body], asset.density * sum(p.volume for p in asset.pieces), rtol=1e-6)


def test_home_pose_is_contact_free_and_objects_rest_on_the_table(sync_scene):
    m, d = sync_scene.model, mujoco.MjData(sync_scene.model)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    for _ in range(200):
        mujoco.mj_step(m, d)
    robot_geoms = {g for g in range(m.ngeom) if m.geom_contype[g] & (4 | 8)}
    pairs = {(d.contact[i].geom1, d.contact[i].geom2) for i in range(d.ncon)}
    assert not any(a in robot_geoms or b in robot_geoms for a, b in pairs)
    for o in sync_scene.info.objects:
        assert abs(d.xpos[o.body][2] - sync_scene.info.table_top) < 2e-3  # bottom-centred frames rest at the top


def test_single_arm_one_step_base_is_welded(builtin):
    from demobot.tasks.registry import TASK
    from tests.conftest import task_config

    scene = build_scene(TASK.build(task_config("single_one_step")).scene_config())
    assert scene.info.object("base").qpos_adr is None and scene.info.object("peg").qpos_adr is not None


def test_save_load_roundtrip(sync_scene, tmp_path):
    sync_scene.save(tmp_path / "s.pkl")
    s = Scene.load(tmp_path / "s.pkl")
    assert s.model.nq == sync_scene.model.nq and np.allclose(s.info.home_qpos, sync_scene.info.home_qpos)
    (tmp_path / "bad.pkl").write_bytes(b"not a scene")
    with pytest.raises(ConfigError, match="bad.pkl"):
        Scene.load(tmp_path / "bad.pkl")


def test_bad_physics_option_is_named():
    cfg = SceneConfig.from_dict({"robots": [{"name": "a", "arm": "ur3", "hand": "allegro_right"}],
                                 "physics": {"cone": "round"}})
    with pytest.raises(ConfigError, match="physics.cone"):
        build_scene(cfg)


@pytest.mark.parametrize("physics, field", [({"object_solref": [0.004, 1]}, "object_solref"),
                                            ({"object_solimp": [0.99, 0.9, 0.001]}, "object_solimp")])
def test_bad_contact_parameters_are_named(physics, field):
    cfg = SceneConfig.from_dict({"robots": [{"name": "a", "arm": "ur3", "hand": "allegro_right"}], "physics": physics})
    with pytest.raises(ConfigError, match=f"physics.{field}"):
        build_scene(cfg)


def test_object_contact_parameters_reach_the_objects_and_the_table_and_robots_keep_theirs():
    cfg = SceneConfig.from_dict({"robots": [{"name": "a", "arm": "ur3", "hand": "allegro_right"}], "visual": False,
                                 "objects": [{"name": "peg", "shape": "peg", "pos": [0.45, 0.3]}],
                                 "physics": {"object_solref": [0.01, 1], "object_solimp": [0.95, 0.99, 0.001]}})
    m = build_scene(cfg).model
    rigid = (m.geom_contype & 3) != 0  # the table's and the objects' bits (builder.TABLE | OBJECT)
    robot = ((m.geom_contype != 0) | (m.geom_conaffinity != 0)) & ~rigid
    assert rigid.sum() >= 3 and robot.sum() > 10
    assert np.allclose(m.geom_solref[rigid], [0.01, 1]) and np.allclose(m.geom_solimp[rigid, :3], [0.95, 0.99, 0.001])
    assert np.allclose(m.geom_solref[robot], [0.02, 1]) and np.allclose(m.geom_solimp[robot, :3], [0.9, 0.95, 0.001])
    assert (m.geom_solmix[robot] > 100 * m.geom_solmix[rigid].max()).all()  # a robot's contact keeps its softness


def test_without_meshes_the_robot_colliders_are_what_a_default_render_shows(sync_task, sync_scene):
    """The training scenes (``visual=False``) drop the robot's meshes: their colliders must then be in a
    geom group MuJoCo renders by default (0-2), or the eval video shows the objects without the robot."""
    from demobot.scene.builder import build_scene

    bare = build_scene(sync_task.scene_config(visual=False)).model
    for m, shown in ((bare, True), (sync_scene.model, False)):
        robot = [g for g in range(m.ngeom) if (m.geom_contype[g] or m.geom_conaffinity[g])
                 and mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, int(m.geom_bodyid[g])).startswith(("left/", "right/"))]
        assert robot and all((m.geom_group[g] <= 2) == shown for g in robot)
