import torch

from demobot.sim.mujoco_cpu import MujocoCPUSim


def _hold(sim):
    info = sim.info
    qa, da = torch.as_tensor(info.actuator_qpos_adr), torch.as_tensor(info.actuator_dof_adr)
    target = torch.as_tensor(info.home_qpos)[qa] + 0.05

    def ctrl(s):
        tau = torch.as_tensor(info.kp) * (target - s.get("qpos")[:, qa]) - torch.as_tensor(info.kd) * s.get("qvel")[:, da]
        return tau.clamp(-torch.as_tensor(info.effort), torch.as_tensor(info.effort))

    return ctrl


def test_snapshot_restore_reproduces_the_trajectory_exactly(sync_scene):
    sim = MujocoCPUSim(sync_scene, num_worlds=3, nthread=2)
    ctrl = _hold(sim)
    sim.step(20, ctrl)
    snap = sim.snapshot([1])
    sim.step(30, ctrl)
    ref = sim.get("qpos")[1].clone()
    sim.restore(snap, [2])
    sim.reset(torch.tensor([False, True, False]))
    sim.restore(snap, [1])
    sim.step(30, ctrl)
    assert torch.equal(sim.get("qpos")[1], ref)  # float64 snapshots: bit-exact
    assert torch.equal(sim.get("qpos")[2], ref)  # restored from the same snapshot into another world
    assert not torch.equal(sim.get("qpos")[0], ref)  # never restored: 30 steps further along


def test_reset_by_mask_only_touches_masked_worlds(sync_scene):
    sim = MujocoCPUSim(sync_scene, num_worlds=2, nthread=1)
    sim.step(10, _hold(sim))
    moved = sim.get("qpos")[1].clone()
    sim.reset(torch.tensor([True, False]))
    assert torch.allclose(sim.get("qpos")[0], torch.as_tensor(sync_scene.info.home_qpos))
    assert torch.equal(sim.get("qpos")[1], moved)
    assert float(sim.get("time")[0]) == 0.0 and float(sim.get("time")[1]) > 0


def test_contacts_and_nan_flags(sync_scene):
    sim = MujocoCPUSim(sync_scene, num_worlds=2, nthread=1)
    sim.step(5)
    assert (sim.contact_count() > 0).all()  # the objects rest on the table
    assert not sim.nan().any() and not sim.overflow().any()
    qvel = sim.get("qvel").clone()
    qvel[1, 0] = float("nan")
    sim.set("qvel", qvel)
    assert sim.nan().tolist() == [False, True]


def test_overflow_flag_is_cleared_for_restored_worlds(sync_scene):
    import mujoco

    sim = MujocoCPUSim(sync_scene, num_worlds=2, nthread=1)
    for d in sim.datas:  # as if both arenas had filled up
        d.warning[mujoco.mjtWarning.mjWARN_CNSTRFULL].number = 1
    assert sim.overflow().tolist() == [True, True]
    sim.clear_overflow(torch.tensor([False, True]))  # world 1 was restored from a stored state
    assert sim.overflow().tolist() == [True, False]


def test_body_poses_are_batch_first(sync_scene):
    sim = MujocoCPUSim(sync_scene, num_worlds=4, nthread=2)
    r = sync_scene.info.robots[0]
    pos, quat = sim.body_pose(r.fingertip_bodies)
    assert pos.shape == (4, 4, 3) and quat.shape == (4, 4, 4)
    assert torch.allclose(quat.norm(dim=-1), torch.ones(4, 4, dtype=quat.dtype))
