"""The prior diagnostics on the short sync demo's artifact: FK consistency, a known penetration, the replay."""
import numpy as np

from demobot.diagnostics.prior_replay import diagnose, hand_table_penetration, palm_off_target
from demobot.pipeline.artifact import load_processed
from tests.conftest import compose_config


def test_palm_is_on_target_where_the_arm_ik_reached_it(sync_processed, sync_scene):
    _, arrays = load_processed(sync_processed, task="sync")
    off = palm_off_target(sync_scene, arrays)
    for name, d in off.items():
        assert d.shape == (len(arrays["q"]),)
        assert d[arrays["reachable"]].max() < 1e-3, (name, d[arrays["reachable"]].max())


def test_a_hand_put_under_the_table_top_is_measured_that_deep(sync_processed, sync_scene):
    _, arrays = load_processed(sync_processed, task="sync")
    arrays = {k: v[:2].copy() for k, v in arrays.items() if k in ("q", "hand_base_left", "hand_base_right")}
    free = hand_table_penetration(sync_scene, arrays)
    assert all(d.max() < 0.01 for d in free.values()), free  # frame 0: hands high above the table
    # the left hand 0.2 m lower than the lowest its colliders were: at least 0.2 m minus its clearance down
    low = {**arrays, "hand_base_left": arrays["hand_base_left"].copy()}
    clear = arrays["hand_base_left"][0, 2, 3] - sync_scene.info.table_top
    low["hand_base_left"][:, 2, 3] -= clear + 0.05  # the palm frame 5 cm below the table top
    deep = hand_table_penetration(sync_scene, low)
    assert deep["left"].min() >= 0.05 - 1e-6 and np.allclose(deep["right"], free["right"])


def test_diagnose_reports_every_part(sync_processed):
    cfg = compose_config("+task=sync", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0", "curriculum=[]",
                         "ablation=no_segment")
    rep = diagnose(cfg, sync_processed)
    n_blocks = -(-rep["frames"] // 10)
    for key in ("palm_off_target_mm", "table_penetration_mm"):
        assert set(rep[key]) == {"left", "right"} and all(len(v) == n_blocks for v in rep[key].values())
    assert 0 < rep["replay"]["arm_tracking_err_rad"]["mean"] < 0.1
    assert set(rep["replay"]["object_max_lift_m"]) == {"base", "peg"}
    moved = rep["replay"]["object_moved_mm"]
    for o, lift in rep["replay"]["object_max_lift_m"].items():
        assert len(moved[o]) >= n_blocks and moved[o][0] <= 1  # resting at the start ...
        assert max(moved[o]) >= 1e3 * lift - 1  # ... and a lifted keypoint has moved at least that far


def test_squeeze_closes_only_the_flexion_joints_of_the_holding_hand_while_it_holds(sync_processed):
    from demobot.diagnostics.prior_replay import squeeze_residual
    from demobot.envs.build import make_env

    env = make_env(compose_config("+task=sync", "sim=mujoco"), 1, sync_processed)
    T = 20
    held = {"base": np.zeros(T, bool), "peg": np.zeros(T, bool)}
    held["base"][5:12] = True  # the left hand holds the base in frames 5-11
    res = squeeze_residual(env, held, 0.25).numpy()
    names = env.sim.info.actuator_joint_names()
    left_flex = [i for i, n in enumerate(names) if n.startswith("left/joint_") and n.split("_")[-1] not in
                 ("0.0", "4.0", "8.0", "12.0")]
    assert len(left_flex) == 12 and np.all(res[5:12][:, left_flex] == 0.25)
    assert res.sum() == 0.25 * 12 * 7  # nothing on the arms, the spread joints, the thumb's rotation, the right hand


def test_hand_forces_sign_a_push_down_negative(sync_processed):
    """The peg driven up into a right fingertip: a normal force, pushing the peg down (negative)."""
    import mujoco

    from demobot.diagnostics.prior_replay import hand_forces
    from demobot.envs.build import make_env
    from demobot.scene.info import is_collider

    env = make_env(compose_config("+task=sync", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0"), 1,
                   sync_processed)
    env.reset()
    m, d, info = env.sim.model, env.sim.datas[0], env.sim.info
    assert all(f == [0.0, 0.0] for f in hand_forces(env).values())  # s0: no hand touches an object
    tip = next(g for g in range(m.ngeom) if m.geom_bodyid[g] == info.robot("right").fingertip_bodies[0]
               and is_collider(m, g))
    peg = info.object("peg")
    peg_geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] == peg.body and is_collider(m, g)]
    d.qpos[peg.qpos_adr:peg.qpos_adr + 3] = [*d.geom_xpos[tip][:2], d.geom_xpos[tip][2] - 0.15]  # top 5 cm below
    mujoco.mj_forward(m, d)
    gap = min(mujoco.mj_geomDistance(m, d, tip, g, 0.2, np.zeros(6)) for g in peg_geoms)
    d.qpos[peg.qpos_adr + 2] += gap + 0.002  # straight up until the tip is 2 mm into its top ...
    d.qvel[m.jnt_dofadr[m.body_jntadr[peg.body]] + 2] = 0.5  # ... and moving up into it, as if lifted from below
    mujoco.mj_forward(m, d)
    normal, vertical = hand_forces(env)["right/peg"]
    assert normal > 0 and vertical < 0 and abs(vertical) <= normal + 1e-9
    assert hand_forces(env)["left/base"] == [0.0, 0.0]


def test_segmented_replay_reports_the_episode_as_training_runs_it(sync_processed):
    from demobot.diagnostics.prior_replay import segmented_replay
    from demobot.envs.build import make_env

    cfg = compose_config("+task=sync", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0", "env.segment_timeout=1.0")
    env = make_env(cfg, 1, sync_processed)
    rep = segmented_replay(env)
    labels = [s.label for s in env.task.segments]
    assert rep["sub_goals_reached"] >= 1 and list(rep["reached_at_s"]) == labels[:rep["sub_goals_reached"]]
    assert rep["reached_at_s"]["reach"] > 0  # the prior brings the palms to their objects
    seg = labels[min(rep["sub_goals_reached"], len(labels) - 1)]
    assert rep["ended"].startswith(("timeout", "terminated", "success")) and f"'{seg}'" in rep["ended"]
    assert set(rep["object_moved_mm_by_segment"]) == {"base", "peg"}
    # how far each object moved is reported, not asserted here: the fixture's demo runs 5x faster than a
    # person, so its open hand comes down on the peg within the reach segment (63 mm; the full-speed demo
    # moves neither object there, docs/results/learning_log.md, session 7)
    later = labels[labels.index(seg) + 1:]  # segments the episode never entered record no movement
    assert all(m[s] == 0 for m in rep["object_moved_mm_by_segment"].values() for s in later)
