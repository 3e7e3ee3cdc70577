"""``PPOConfig.cuda_graph``: the sync-free minibatch step, the one a GPU captures in a CUDA graph, run here
uncaptured. It must give the default path's numbers, read nothing back to the host, share checkpoints with
the default path both ways, and leave batches that do not split evenly (and failed captures) to the default
path. The GPU-only tests at the end check the capture itself.
"""
import copy
import importlib.util
import io
import logging
from pathlib import Path

import pytest
import torch
from torchrl.objectives import ClipPPOLoss

from demobot.rl.ppo import _TRAIN_KEYS, PPO, PPOConfig
from tests.envs.host_sync_guard import HostSync, forbid_host_sync, paused

_spec = importlib.util.spec_from_file_location(
    "ppo_update_profile", Path(__file__).resolve().parents[2] / "benchmarks" / "ppo_update_profile.py")
_profile = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_profile)
rollout = _profile.rollout  # the benchmark's synthetic rollout [N, 24], actions sampled from the policy

OBS, ACT, WORLDS = 10, 3, 4  # 96 samples: 4 minibatches of 24
cuda = pytest.mark.skipif(not torch.cuda.is_available(), reason="CUDA graph capture needs a GPU")


def make(seed=0, device="cpu", **kw) -> PPO:
    torch.manual_seed(seed)
    cfg = {"hidden_dims": (32, 32), "min_mini_batch_size": 1, "num_mini_batches": 4, **kw}
    return PPO(OBS, ACT, PPOConfig(**cfg), device)


def train(ppo: PPO, updates: int, first: int = 0) -> list[dict]:
    stats = []
    for u in range(first, first + updates):
        torch.manual_seed(100 + u)  # the same actions and normaliser updates for every PPO at update u
        stats.append(ppo.update(rollout(ppo, WORLDS, OBS, ppo.device)))
    return stats


def assert_same(a: PPO, b: PPO, stats_a: list[dict], stats_b: list[dict], rtol=1e-6, atol=1e-8):
    # on the CPU the two paths agree to the bit; the tolerance leaves room for nothing but rounding
    for (k, pa), pb in zip([*a.actor.named_parameters(), *a.critic.named_parameters()],
                           [*b.actor.parameters(), *b.critic.parameters()]):
        torch.testing.assert_close(pa, pb, rtol=rtol, atol=atol, msg=k)
    for sa, sb in zip(stats_a, stats_b, strict=True):
        assert list(sa) == list(sb)
        assert sa == pytest.approx(sb, rel=rtol, abs=atol)


@pytest.mark.parametrize("schedule,desired_kl", [("adaptive", 0.008), ("adaptive", 1e-7), ("adaptive", 10.0),
                                                 ("fixed", 0.008)])
def test_sync_free_path_gives_the_default_paths_numbers(schedule, desired_kl):
    kw = {"schedule": schedule, "desired_kl": desired_kl}
    a, b = make(**kw), make(cuda_graph=True, **kw)
    sa, sb = train(a, 2), train(b, 2)
    assert b._batch is not None and b.optimizer.param_groups[0]["lr"] is b._lr  # b took the sync-free path
    assert_same(a, b, sa, sb)
    lrs = [s["lr"] for s in sb]
    if schedule == "fixed":
        assert lrs == [5e-4, 5e-4]
    elif desired_kl < 1e-6:
        assert lrs[0] < 5e-4  # every KL far above 2 x desired: the rate shrinks (to its floor)
    elif desired_kl > 1.0:
        assert lrs[0] > 5e-4  # every KL far below desired / 2: the rate grows
    else:
        assert lrs[0] != 5e-4
    assert isinstance(b.learning_rate, float) and b.learning_rate == lrs[-1]


def test_sync_free_step_reads_nothing_back_to_the_host():
    ppo = make(cuda_graph=True)
    step, adam_step, calls = ppo._sync_free_step, ppo.optimizer.step, []

    def guarded_step():
        calls.append(1)
        with forbid_host_sync(object()):
            return step()

    def adam_unguarded(*args, **kwargs):
        # on the CPU torch refuses capturable=True, and the plain Adam reads its step count on the host;
        # on the GPU the capturable Adam keeps it on the device
        with paused():
            return adam_step(*args, **kwargs)

    ppo._sync_free_step, ppo.optimizer.step = guarded_step, adam_unguarded
    train(ppo, 1)
    assert len(calls) == 16  # 4 epochs x 4 minibatches, all under the guard


def test_what_a_graph_reads_keeps_its_storage():
    # a replay reads the tensors the capture saw: parameters, the observation normaliser inside both networks,
    # the rate, the static batch and index; updates, rollouts (normaliser updates) and loads write into them
    ppo = make(cuda_graph=True)
    train(ppo, 1)

    def storage():
        tensors = [*ppo.params, ppo.obs_normalizer.mean, ppo.obs_normalizer.var, ppo._lr, ppo._idx,
                   *ppo._batch.values()]
        return [t.data_ptr() for t in tensors]

    before = storage()
    train(ppo, 1, first=1)
    assert storage() == before
    other = make(seed=1)
    train(other, 1)
    ppo.load_state_dict(other.state_dict())
    assert storage() == before
    assert ppo._graph is None and ppo._warmup_left > 0  # Adam's state tensors are new: capture again


def test_the_losses_host_syncs_are_gone_and_its_values_unchanged():
    ppo = make()
    data = ppo.compute_returns(rollout(ppo, WORLDS, OBS, ppo.device))
    mb = data.select(*_TRAIN_KEYS).reshape(-1)[:24]
    plain = ClipPPOLoss(ppo.actor, ppo.critic, clip_epsilon=0.2, entropy_coeff=5e-5, critic_coeff=0.5,
                        loss_critic_type="l2", normalize_advantage=True, clip_value=0.2, functional=False)
    with pytest.raises(HostSync), forbid_host_sync(object()):
        plain(mb)  # TorchRL's own: the entropy's isfinite().all() and `if self.clip_value:`
    with forbid_host_sync(object()):
        ours = ppo.loss(mb)
    expected = plain(mb)
    assert set(ours.keys()) == set(expected.keys())
    for k in expected.keys():
        assert torch.equal(ours[k], expected[k]), k


@pytest.mark.parametrize("saved_by_sync_free", [False, True])
def test_checkpoints_move_between_the_paths(saved_by_sync_free):
    src = make(cuda_graph=saved_by_sync_free)
    train(src, 1)
    buf = io.BytesIO()
    torch.save(src.state_dict(), buf)
    buf.seek(0)
    sd = torch.load(buf, weights_only=False)
    # the default path's format whoever saved it: a float rate, a plain Adam's groups, step counts on the host
    assert isinstance(sd["learning_rate"], float)
    for group in sd["optimizer"]["param_groups"]:
        assert group["lr"] == sd["learning_rate"] and isinstance(group["lr"], float) and not group["capturable"]
    assert all(s["step"].device.type == "cpu" for s in sd["optimizer"]["state"].values())

    eager, sync_free = make(seed=1), make(seed=1, cuda_graph=True)  # other initial weights, overwritten
    eager.load_state_dict(copy.deepcopy(sd))
    sync_free.load_state_dict(copy.deepcopy(sd))
    assert sync_free.optimizer.param_groups[0]["lr"] is sync_free._lr and float(sync_free._lr) == sd["learning_rate"]
    s_src, s_eager, s_sync_free = train(src, 1, first=1), train(eager, 1, first=1), train(sync_free, 1, first=1)
    assert_same(src, eager, s_src, s_eager)
    assert_same(src, sync_free, s_src, s_sync_free)


def test_a_capturable_adams_state_loads_on_the_cpu():
    # what a CUDA run's capturable Adam holds (a tensor rate, capturable=True): each path puts back its own
    # (torch refuses capturable=True on the CPU, so a capturable Adam itself is only tested on the GPU below)
    src = make()
    train(src, 1)
    sd = src.state_dict()
    foreign = copy.deepcopy(sd)
    for group in foreign["optimizer"]["param_groups"]:
        group["lr"], group["capturable"] = torch.tensor(group["lr"]), True
    for cuda_graph in (False, True):
        ref, ppo = make(seed=1, cuda_graph=cuda_graph), make(seed=1, cuda_graph=cuda_graph)
        ref.load_state_dict(copy.deepcopy(sd))
        ppo.load_state_dict(copy.deepcopy(foreign))  # (a loaded Adam trains the very tensors it was given)
        assert not ppo.optimizer.param_groups[0]["capturable"]
        assert_same(ref, ppo, train(ref, 1, first=1), train(ppo, 1, first=1))


def test_a_batch_that_does_not_split_evenly_takes_the_default_path(caplog):
    a, b = make(num_mini_batches=5), make(num_mini_batches=5, cuda_graph=True)  # 96 samples: 20 + 4 x 19
    before = [p.detach().clone() for p in b.params]
    with caplog.at_level(logging.WARNING, logger="demobot.rl.ppo"):
        sa, sb = train(a, 2), train(b, 2)
    assert len(caplog.records) == 1 and "equal minibatches" in caplog.records[0].message  # once, not per update
    assert b._batch is None  # never took the sync-free path
    assert_same(a, b, sa, sb)
    assert any(not torch.equal(p0, p) for p0, p in zip(before, b.params))  # and it trained


def test_a_failed_capture_falls_back_to_the_default_path(monkeypatch, caplog):
    a, b = make(), make(cuda_graph=True)
    b._capture = True  # as on a GPU; the capture's first call then fails as a broken capture would

    def refuse(*args, **kwargs):
        raise RuntimeError("capture refused")

    monkeypatch.setattr(torch.cuda, "Stream", refuse)
    with caplog.at_level(logging.WARNING, logger="demobot.rl.ppo"):
        sa, sb = train(a, 2), train(b, 2)
    assert len(caplog.records) == 1 and "RuntimeError: capture refused" in caplog.records[0].message
    assert not b._sync_free and not b._capture
    group = b.optimizer.param_groups[0]
    assert isinstance(group["lr"], float) and not group["capturable"]
    assert_same(a, b, sa, sb)  # no step lost or repeated


# --------------------------------------------------------------------------------------------- GPU only
# the capturable Adam rounds differently from the plain one (bias corrections in float32 on the device), and
# cuBLAS may pick other kernels under capture: close, not equal
GPU_TOL = {"rtol": 1e-4, "atol": 1e-5}


@cuda
@pytest.mark.parametrize("schedule", ["adaptive", "fixed"])
def test_the_captured_step_matches_the_default_path_on_the_gpu(schedule):
    a, b = make(device="cuda", schedule=schedule), make(device="cuda", schedule=schedule, cuda_graph=True)
    sa, sb = train(a, 2), train(b, 2)
    assert b._capture and b._graph is not None  # 16 steps an update: 3 warm-ups, the capture, replays
    assert_same(a, b, sa, sb, **GPU_TOL)


@cuda
def test_checkpoints_move_between_the_paths_on_the_gpu():
    for saved_by_graph in (False, True):
        src = make(device="cuda", cuda_graph=saved_by_graph)
        train(src, 1)
        sd = src.state_dict()
        for cuda_graph in (False, True):
            ref, ppo = make(seed=1, device="cuda"), make(seed=1, device="cuda", cuda_graph=cuda_graph)
            ref.load_state_dict(copy.deepcopy(sd))
            ppo.load_state_dict(copy.deepcopy(sd))
            assert ppo.optimizer.param_groups[0]["capturable"] == cuda_graph
            assert_same(ref, ppo, train(ref, 1, first=1), train(ppo, 1, first=1), **GPU_TOL)
            assert ppo._graph is not None or not cuda_graph  # captured again after the load


@pytest.mark.parametrize("cuda_graph", [False, True])
def test_the_adaptive_rates_bounds_are_the_configs(cuda_graph):
    # desired_kl far below any KL: every step shrinks the rate, to the configured floor (not rsl_rl's 1e-5)
    ppo = make(cuda_graph=cuda_graph, desired_kl=1e-9, learning_rate=1e-5, min_learning_rate=2e-6)
    assert [s["lr"] for s in train(ppo, 2)] == [pytest.approx(2e-6)] * 2
    # far above: it grows to the configured ceiling
    ppo = make(cuda_graph=cuda_graph, desired_kl=1e3, max_learning_rate=6e-4)
    assert train(ppo, 1)[0]["lr"] == pytest.approx(6e-4)


def test_the_adaptive_rates_bounds_are_checked():
    with pytest.raises(ValueError, match="ppo.min_learning_rate"):
        make(min_learning_rate=1e-2, max_learning_rate=1e-3)
