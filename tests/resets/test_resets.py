import torch

from demobot.resets.base import ResetStrategy
from demobot.resets.success_gated import SuccessGatedReset
from demobot.sim.mujoco_cpu import MujocoCPUSim


def test_initial_reset_randomises_objects_within_the_report_ranges(sync_scene):
    sim = MujocoCPUSim(sync_scene, num_worlds=16, nthread=2)
    r = ResetStrategy(16, generator=torch.Generator().manual_seed(0))
    r.reset(sim, torch.ones(16, dtype=torch.bool))
    for o in sync_scene.info.objects:
        q = sim.get("qpos")[:, o.qpos_adr:o.qpos_adr + 7]
        dxy = q[:, :2] - torch.as_tensor(o.init_pos[:2])
        assert dxy.abs().max() <= 0.10 + 1e-9 and dxy.std() > 0.02
        yaw = 2 * torch.atan2(q[:, 6], q[:, 3])  # init yaw is 0
        assert yaw.abs().max() <= 0.10 + 1e-6 and yaw.std() > 0.01
    robot_q = sim.get("qpos")[:, sync_scene.info.actuator_qpos_adr]
    assert torch.allclose(robot_q, torch.as_tensor(sync_scene.info.home_qpos[sync_scene.info.actuator_qpos_adr]))


def _mask(n, ids):
    return torch.zeros(n, dtype=torch.bool).index_fill_(0, torch.tensor(ids), True)


def test_success_gated_restores_stored_states_and_advances_the_segment(sync_scene):
    sim = MujocoCPUSim(sync_scene, num_worlds=4, nthread=2)
    gen = torch.Generator().manual_seed(0)
    never_init = SuccessGatedReset(4, num_segments=3, generator=gen, p_init=0.0, capacity=8)
    sim.step(20)
    never_init.record_success(sim, _mask(4, [0]), torch.zeros(4, dtype=torch.long))  # world 0 completed S_0
    stored = sim.get("qpos")[0].clone()
    assert never_init.count.tolist() == [1, 0, 0] and never_init.head.tolist() == [1, 0, 0]
    sim.reset(torch.ones(4, dtype=torch.bool))
    start = never_init.reset(sim, _mask(4, [1, 2, 3]), failed_segment=torch.tensor([1, 1, 1, 0]))
    assert start.tolist()[1:] == [1, 1, 0]  # failed in S_1 -> restart S_1 from S_0's end; S_0 has no S_-1
    assert torch.equal(sim.get("qpos")[1], stored) and torch.equal(sim.get("qpos")[2], stored)
    assert not torch.equal(sim.get("qpos")[3], stored)


def test_success_gated_ring_buffer_ranks_the_masked_worlds_and_wraps(sync_scene):
    """Masked worlds fill consecutive slots from the head in world order; the others only touch the spare row."""
    sim = MujocoCPUSim(sync_scene, num_worlds=6, nthread=1)
    r = SuccessGatedReset(6, num_segments=3, generator=torch.Generator().manual_seed(0), capacity=4)
    qpos = sim.get("qpos").clone()
    qpos[:, 0] = torch.arange(6, dtype=qpos.dtype)  # a world id in the first qpos entry
    sim.set("qpos", qpos)
    seg = torch.tensor([0, 1, 0, 0, 1, 0])
    r.record_success(sim, _mask(6, [0, 2, 3, 4]), seg)  # S_0: worlds 0, 2, 3; S_1: world 4
    buf0, buf1 = r.buffers[0].qpos[:, 0], r.buffers[1].qpos[:, 0]
    assert buf0[:3].tolist() == [0, 2, 3] and buf1[:1].tolist() == [4]
    assert r.count.tolist() == [3, 1, 0] and r.head.tolist() == [3, 1, 0]
    r.record_success(sim, _mask(6, [1, 5]), torch.tensor([0, 0, 0, 0, 0, 0]))  # two more into S_0: wraps
    assert r.buffers[0].qpos[:4, 0].tolist() == [5, 2, 3, 1]
    assert r.count.tolist() == [4, 1, 0] and r.head.tolist() == [1, 1, 0]
    assert r.buffers[2] is None  # the last segment's end is a success, never a restart point


def test_success_gated_with_p_init_one_is_the_plain_reset(sync_scene):
    sim = MujocoCPUSim(sync_scene, num_worlds=2, nthread=1)
    r = SuccessGatedReset(2, num_segments=3, generator=torch.Generator().manual_seed(0), p_init=1.0)
    r.record_success(sim, _mask(2, [0, 1]), torch.tensor([0, 0]))
    assert r.reset(sim, _mask(2, [0, 1]), failed_segment=torch.tensor([1, 1])).tolist() == [0, 0]
    state = r.state_dict()
    r2 = SuccessGatedReset(2, num_segments=3, p_init=0.0)
    r2.load_state_dict(state)
    assert int(r2.count[0]) == 2 and r2.buffers[0].qpos.shape[0] == r2.capacity + 1


def test_p_init_fraction_goes_to_s0(sync_scene):
    sim = MujocoCPUSim(sync_scene, num_worlds=64, nthread=2)
    r = SuccessGatedReset(64, num_segments=2, generator=torch.Generator().manual_seed(3), p_init=0.9)
    r.record_success(sim, _mask(64, [0]), torch.zeros(64, dtype=torch.long))
    every = torch.ones(64, dtype=torch.bool)
    starts = torch.cat([r.reset(sim, every, failed_segment=torch.ones(64, dtype=torch.long)) for _ in range(5)])
    frac_init = (starts == 0).float().mean().item()
    assert 0.8 < frac_init < 0.97
