"""The environment step and the masked resets wait for the device nowhere (issue 6: graph-capturable).

Checked on CPU MuJoCo with the guard of host_sync_guard.py, which turns every host-syncing torch call
outside the simulator into an error; on the GPU the same code then issues no synchronisation.
"""
import pytest
import torch

from tests.envs.host_sync_guard import HostSync, forbid_host_sync
from tests.envs.test_residual_env import env_for


def test_the_guard_catches_a_sync():
    x = torch.ones(3)

    class _Sim:
        pass

    with forbid_host_sync(_Sim()):
        for bad in (lambda: bool(x.any()), lambda: x[x > 0], lambda: x.nonzero(), lambda: float(x.sum()),
                    lambda: torch.tensor([1.0, 2.0]), lambda: torch.as_tensor([1, 2])):
            try:
                bad()
            except HostSync:
                continue
            raise AssertionError("the guard let a host sync through")
        torch.where(x > 0, x, 0.0).sum()  # masked tensor work is fine
        torch.as_tensor(x)  # as is a tensor that already is one


@pytest.mark.parametrize("switches", [(), ("env.switch_blend_s=0.1", "env.reach_min_phase=0.01", "env.goal_min_phase=0.01", "env.goal_hold_s=0.02")])
def test_step_and_masked_reset_do_not_wait_for_the_device(sync_processed, switches):
    # every hand within reach: segments advance (success-gated buffer writes, restarts from the buffer),
    # and a short segment timeout makes worlds fail and reset within a few steps
    e = env_for(sync_processed, "env.delta_reach=1.0", "env.delta_reach_rot=4.0", "reset.p_init=0.0", "env.segment_timeout=0.05",
                "env.timeout_pad_s=0.0", *switches, n=4)
    td = e.reset()
    td["action"] = torch.zeros(4, e.nu)
    e._step(td)  # first step outside the guard: the success-gated buffers are allocated once here
    advanced = resets = 0
    for _ in range(12):
        with forbid_host_sync(e.sim):
            out = e._step(td)
            done = out["done"].reshape(4)
            nxt = e.reset_where(out.select("observation", "done", "terminated", "truncated"), done)
        assert not nxt["done"].any() and torch.isfinite(nxt["observation"]).all()
        advanced = max(advanced, int(e.seg.max()))
        resets += int(done.sum())
    assert advanced >= 1 and resets >= 1  # both paths ran under the guard
    assert int(e.c.reset.count[0]) >= 1
    assert e.stats.finished  # the ended episodes are read back after the guarded steps
