"""mujoco_warp (Warp's CPU kernels here, the GPU kernels on CUDA) against CPU MuJoCo.

The first Warp step compiles its kernels (~1 min on a cold cache, then cached in ~/.cache/warp), so
one Warp simulator is shared by the tests of this module.
"""
import pytest
import torch

from demobot.sim.mujoco_cpu import MujocoCPUSim

STEPS = 100
# Measured here: robot joints agree to ~3e-7 rad over 100 steps; the resting objects to ~5e-4 m
# (their contacts settle in float32 on Warp versus float64 on CPU MuJoCo).
TOL_ROBOT_RAD, TOL_OBJECT = 1e-4, 2e-3


@pytest.fixture(scope="module")
def warp_sim(sync_scene):
    from demobot.sim.mujoco_warp import MujocoWarpSim

    return MujocoWarpSim(sync_scene, num_worlds=4, device="cpu", nconmax=64, njmax=256)


def _controller(info, device):
    f = dict(dtype=torch.float64, device=device)
    qa = torch.as_tensor(info.actuator_qpos_adr, device=device)
    da = torch.as_tensor(info.actuator_dof_adr, device=device)
    kp, kd, eff = (torch.as_tensor(x, **f) for x in (info.kp, info.kd, info.effort))
    offsets = torch.linspace(-0.1, 0.1, 4, **f)[:, None]  # a different target per world
    target = torch.as_tensor(info.home_qpos, **f)[qa] + offsets

    def ctrl(sim):
        q, qd = sim.get("qpos")[:, qa].double(), sim.get("qvel")[:, da].double()
        return (kp * (target - q) - kd * qd).clamp(-eff, eff)

    return ctrl, qa


def test_trajectories_agree_over_100_steps(sync_scene, warp_sim):
    cpu = MujocoCPUSim(sync_scene, num_worlds=4, nthread=2)
    warp_sim.reset(torch.ones(4, dtype=torch.bool))
    ctrl, qa = _controller(sync_scene.info, "cpu")
    for _ in range(STEPS):
        cpu.step(1, ctrl)
        warp_sim.step(1, ctrl)
    dq = (warp_sim.get("qpos").double() - cpu.get("qpos")).abs()
    robot = dq[:, qa].max().item()
    objects = max(dq[:, o.qpos_adr:o.qpos_adr + 7].max().item() for o in sync_scene.info.objects)
    assert robot < TOL_ROBOT_RAD, robot
    assert objects < TOL_OBJECT, objects
    moved = (cpu.get("qpos")[:, qa] - torch.as_tensor(sync_scene.info.home_qpos)[qa]).abs().max()
    assert moved > 0.05  # the controller really moved the robots
    assert torch.equal(warp_sim.contact_count(), cpu.contact_count())
    assert not warp_sim.overflow().any() and not warp_sim.nan().any()


def test_warp_reset_mask_and_snapshot_restore(sync_scene, warp_sim):
    warp_sim.reset(torch.ones(4, dtype=torch.bool))
    ctrl, _ = _controller(sync_scene.info, "cpu")
    for _ in range(10):
        warp_sim.step(1, ctrl)
    snap = warp_sim.snapshot([0])
    for _ in range(10):
        warp_sim.step(1, ctrl)
    ref = warp_sim.get("qpos")[0].clone()
    warp_sim.restore(snap, [3])
    for _ in range(10):
        warp_sim.step(1, ctrl)
    # world 3 now replays world 0's last 10 steps, under world 3's controller target
    assert (warp_sim.get("qpos")[3] - ref).abs().max() < 0.2
    warp_sim.reset(torch.tensor([False, True, False, False]))
    home = torch.as_tensor(sync_scene.info.home_qpos, dtype=torch.float32)
    assert torch.allclose(warp_sim.get("qpos")[1], home, atol=1e-6)
    assert not torch.allclose(warp_sim.get("qpos")[0], home, atol=1e-3)
    assert float(warp_sim.get("time")[1]) == 0.0


def test_warp_overflow_is_lost_buffers_not_solver_iteration_limits(warp_sim):
    import mujoco_warp as mjw

    ot = mjw.OverflowType
    words = [0, ot.ITERATIONS, ot.LS_ITERATIONS | ot.ITERATIONS, ot.NEFC | ot.ITERATIONS]
    warp_sim._overflow.copy_(torch.tensor([int(w) for w in words], dtype=warp_sim._overflow.dtype))
    try:
        # a solver stopped at its iteration limit leaves a valid state (CPU MuJoCo does not flag it either)
        assert warp_sim.overflow().tolist() == [False, False, False, True]
        warp_sim.clear_overflow(torch.tensor([False, False, False, True]))  # as after a restore into world 3
        assert warp_sim._overflow.tolist() == [0, int(ot.ITERATIONS), int(ot.LS_ITERATIONS | ot.ITERATIONS), 0]
    finally:
        warp_sim._overflow.zero_()
