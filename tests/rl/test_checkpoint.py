import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
import torch

from demobot.rl.checkpoint import (
    FORMAT,
    CheckpointDir,
    CheckpointError,
    find_resume,
    load_checkpoint,
    save_checkpoint,
)

ROOT = Path(__file__).resolve().parents[2]


def _state(iteration=0):
    net = torch.nn.Linear(4, 2)
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    net(torch.randn(3, 4)).sum().backward()
    opt.step()  # Adam's moment buffers exist only after a step
    gen = torch.Generator().manual_seed(7)
    return {"iteration": iteration, "model": net.state_dict(), "optimizer": opt.state_dict(),
            "torch_rng": gen.get_state(), "numpy_rng": np.random.default_rng(3).bit_generator.state,
            "obs_mean": np.arange(4.0), "config": {"lr": 1e-3, "tags": ("a", "b")}}


def test_round_trip_restores_generator_and_optimizer(tmp_path):
    state = _state(iteration=12)
    path = save_checkpoint(tmp_path / "c.pt", state)
    back = load_checkpoint(path)
    assert back["format"] == FORMAT and back["iteration"] == 12
    assert back["config"] == state["config"]
    np.testing.assert_array_equal(back["obs_mean"], state["obs_mean"])
    # the generator continues the same stream as the one saved
    g1, g2 = torch.Generator(), torch.Generator()
    g1.set_state(state["torch_rng"])
    g2.set_state(back["torch_rng"])
    assert torch.equal(torch.rand(5, generator=g1), torch.rand(5, generator=g2))
    net = torch.nn.Linear(4, 2)
    net.load_state_dict(back["model"])
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    opt.load_state_dict(back["optimizer"])
    assert torch.equal(opt.state_dict()["state"][0]["exp_avg"], state["optimizer"]["state"][0]["exp_avg"])
    rng = np.random.default_rng()
    rng.bit_generator.state = back["numpy_rng"]
    assert rng.random() == np.random.default_rng(3).random()


def test_iteration_argument_wins_and_is_required(tmp_path):
    assert load_checkpoint(save_checkpoint(tmp_path / "a.pt", {"x": 1}, iteration=5))["iteration"] == 5
    with pytest.raises(TypeError):
        save_checkpoint(tmp_path / "b.pt", {"x": 1})


def test_truncated_file_names_it(tmp_path):
    path = save_checkpoint(tmp_path / "c.pt", {**_state(), "big": torch.randn(20000)})
    data = path.read_bytes()
    for n in (0, 10, len(data) // 2, len(data) - 20):
        path.write_bytes(data[:n])
        with pytest.raises(CheckpointError, match=str(path)) as e:
            load_checkpoint(path)
        assert "\n" not in str(e.value)


def test_missing_and_foreign_files(tmp_path):
    with pytest.raises(CheckpointError, match="no such file"):
        load_checkpoint(tmp_path / "nope.pt")
    torch.save({"model": {}}, tmp_path / "foreign.pt")
    with pytest.raises(CheckpointError, match="not a DemoBot checkpoint"):
        load_checkpoint(tmp_path / "foreign.pt")
    torch.save({"format": "demobot-ckpt-99"}, tmp_path / "future.pt")
    with pytest.raises(CheckpointError, match="demobot-ckpt-99"):
        load_checkpoint(tmp_path / "future.pt")


def test_keep_prunes_to_newest(tmp_path):
    ckpts = CheckpointDir(tmp_path / "checkpoints", keep=3)
    for it in (1, 2, 10, 3, 11):
        ckpts.save(it, {"v": it})
    assert [p.name for p in ckpts.checkpoints()] == ["ckpt_000003.pt", "ckpt_000010.pt", "ckpt_000011.pt"]


def test_stale_tmp_files_are_cleaned_on_save(tmp_path):
    ckpts = CheckpointDir(tmp_path, keep=2)
    stale, fresh = tmp_path / ".ckpt_000001.pt.abc.tmp", tmp_path / ".ckpt_000002.pt.def.tmp"
    stale.write_bytes(b"half")
    fresh.write_bytes(b"half")
    os.utime(stale, (time.time() - 3600,) * 2)
    ckpts.save(3, {})
    assert not stale.exists() and fresh.exists()


def test_latest_loadable_skips_corrupt_newest(tmp_path):
    ckpts = CheckpointDir(tmp_path, keep=5)
    for it in (1, 2, 3):
        ckpts.save(it, {"v": it})
    ckpts.path(3).write_bytes(ckpts.path(3).read_bytes()[:50])
    with pytest.warns(UserWarning, match="ckpt_000003.pt"):
        path, state = ckpts.latest_loadable()
    assert path == ckpts.path(2) and state["v"] == 2
    assert CheckpointDir(tmp_path / "empty").latest_loadable() is None


def test_find_resume(tmp_path):
    assert find_resume(None, []) is None and find_resume("", []) is None and find_resume("None", []) is None
    old, new, empty = tmp_path / "old", tmp_path / "new", tmp_path / "empty"
    CheckpointDir(old / "checkpoints").save(50, {})
    time.sleep(0.02)
    CheckpointDir(new / "checkpoints").save(4, {})
    (empty / "checkpoints").mkdir(parents=True)
    assert find_resume("auto", [old, new, empty]) == new / "checkpoints" / "ckpt_000004.pt"
    assert find_resume("auto", [empty, tmp_path / "absent"]) is None
    assert find_resume(str(old), []) == old / "checkpoints" / "ckpt_000050.pt"
    assert find_resume(old / "checkpoints" / "ckpt_000050.pt", []) == old / "checkpoints" / "ckpt_000050.pt"
    with pytest.raises(CheckpointError, match="gone.pt"):
        find_resume(str(tmp_path / "gone.pt"), [])
    with pytest.raises(CheckpointError, match="no loadable"):
        find_resume(str(empty), [])
    # a corrupt newest checkpoint is passed over
    p = CheckpointDir(new / "checkpoints").save(5, {})
    p.write_bytes(b"")
    with pytest.warns(UserWarning):
        assert find_resume("auto", [old, new]) == new / "checkpoints" / "ckpt_000004.pt"


WRITER = textwrap.dedent("""
    import sys, torch
    sys.path.insert(0, sys.argv[2])
    from demobot.rl.checkpoint import CheckpointDir
    ckpts = CheckpointDir(sys.argv[1], keep=1000)
    blob = torch.randn(4_000_000)  # 16 MB: the kill lands mid-write most of the time
    it = 0
    while True:
        ckpts.save(it, {"blob": blob, "it": it})
        print(it, flush=True)
        it += 1
""")


def test_sigkill_mid_write_leaves_only_complete_checkpoints(tmp_path):
    folder = tmp_path / "checkpoints"
    proc = subprocess.Popen([sys.executable, "-c", WRITER, str(folder), str(ROOT)], stdout=subprocess.PIPE, text=True)
    try:
        for _ in range(2):  # wait for two complete saves, then kill during a later one
            assert proc.stdout.readline(), "writer died before saving"
        time.sleep(0.05)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
        proc.stdout.close()
    assert proc.returncode == -signal.SIGKILL
    files = CheckpointDir(folder).checkpoints()
    assert len(files) >= 2
    for path in files:
        state = load_checkpoint(path)
        assert state["it"] == state["iteration"] and state["blob"].numel() == 4_000_000


def test_policy_checkpoint_keeps_what_eval_loads_and_refuses_a_resume(tmp_path):
    from demobot.rl.checkpoint import save_policy_checkpoint
    from demobot.rl.ppo import PPO
    from demobot.rl.trainer import Trainer

    ppo = PPO(6, 2)
    big = {"sim": {"qpos": torch.zeros(4096, 60)}, "reset": {"stored": torch.zeros(4096, 5, 200)},
           "curricula": {"goal_threshold": {"delta": 0.03}}}
    save_checkpoint(tmp_path / "ckpt_000007.pt", {"iteration": 7, "env_steps": 99, "ppo": ppo.state_dict(),
                                                   "env": big, "td": {"observation": torch.zeros(4096, 6)},
                                                   "task": "sync", "obs_dim": 6})
    out = save_policy_checkpoint(tmp_path / "ckpt_000007.pt", tmp_path / "policy.pt")
    slim = load_checkpoint(out)
    assert slim["policy_only"] and slim["iteration"] == 7 and slim["obs_dim"] == 6
    assert slim["env"] == {"curricula": {"goal_threshold": {"delta": 0.03}}}  # eval.thresholds=trained reads it
    assert "td" not in slim and out.stat().st_size < (tmp_path / "ckpt_000007.pt").stat().st_size / 4
    fresh = PPO(6, 2)
    fresh.load_state_dict(slim["ppo"])  # what stage=eval does with it
    obs = torch.randn(3, 6)
    assert torch.equal(fresh.act_inference(obs), ppo.act_inference(obs))
    with pytest.raises(CheckpointError, match="policy-only checkpoint"):
        Trainer.load_state(None, slim)  # refused before anything is touched
