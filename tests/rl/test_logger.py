import sys
import warnings

import numpy as np
import pytest
import torch

from demobot.errors import ConfigError
from demobot.rl.logger import MetricsLogger, read_metrics, wandb_mode


def test_growing_columns_are_kept_in_first_seen_order(tmp_path):
    log = MetricsLogger(tmp_path)
    log.log({"reward": 1.5, "loss": torch.tensor(0.25)}, step=0)
    log.log({"reward": np.float32(2.0), "stage": 1}, step=1)
    log.log({"success": True}, step=2)
    log.close()
    lines = (tmp_path / "metrics.csv").read_text().splitlines()
    assert lines[0] == "step,reward,loss,stage,success"
    assert lines[1:] == ["0,1.5,0.25,,", "1,2.0,,1,", "2,,,,1"]
    assert log.rows[1] == {"step": 1, "reward": 2.0, "stage": 1}


def test_read_back_parses_numbers_and_drops_empty_cells(tmp_path):
    with MetricsLogger(tmp_path) as log:
        for step in range(4):
            log.log({"reward": step / 2, "note": "warmup" if step == 0 else "run"}, step=step * 10)
        log.log({"extra": 7}, step=40)
    rows = read_metrics(tmp_path / "metrics.csv")
    assert rows[0] == {"step": 0, "reward": 0.0, "note": "warmup"}
    assert rows[-1] == {"step": 40, "extra": 7.0}
    assert isinstance(rows[2]["step"], int) and isinstance(rows[2]["reward"], float)
    assert read_metrics(tmp_path / "missing.csv") == []


def test_resume_rows_up_to_checkpoint_step(tmp_path):
    first, second = tmp_path / "run1", tmp_path / "run2"
    with MetricsLogger(first) as log:
        for step in range(10):
            log.log({"reward": float(step)}, step=step)
    carried = read_metrics(first / "metrics.csv", upto_step=6)
    assert [r["step"] for r in carried] == list(range(7))
    with MetricsLogger(second, resume_rows=carried) as log:
        assert (second / "metrics.csv").exists()  # the carried history is on disk before the first new row
        log.log({"reward": 70.0, "kl": 0.01}, step=7)
    rows = read_metrics(second / "metrics.csv")
    assert [r["step"] for r in rows] == list(range(8)) and rows[-1] == {"step": 7, "reward": 70.0, "kl": 0.01}


def test_bad_backend_and_mode_are_config_errors(tmp_path):
    with pytest.raises(ConfigError, match="logger.backend"):
        MetricsLogger(tmp_path, backend="tensorboard")
    with pytest.raises(ConfigError, match="logger.wandb.mode"):
        MetricsLogger(tmp_path, backend="wandb", wandb={"mode": "sometimes"})


def test_auto_mode_is_online_only_when_logged_in(tmp_path, monkeypatch):
    monkeypatch.delenv("WANDB_MODE", raising=False)
    monkeypatch.delenv("WANDB_API_KEY", raising=False)
    monkeypatch.delenv("WANDB_BASE_URL", raising=False)
    netrc = tmp_path / "netrc"
    monkeypatch.setenv("NETRC", str(netrc))
    assert wandb_mode("auto") == "offline"  # no netrc at all
    netrc.write_text("machine example.com login u password p\n")
    assert wandb_mode("auto") == "offline"
    netrc.write_text("machine api.wandb.ai login user password " + "k" * 40 + "\n")
    assert wandb_mode("auto") == "online"
    netrc.unlink()
    monkeypatch.setenv("WANDB_API_KEY", "k" * 40)
    assert wandb_mode("auto") == "online"
    monkeypatch.setenv("WANDB_MODE", "disabled")
    assert wandb_mode("auto") == "disabled" and wandb_mode("offline") == "offline"


@pytest.fixture
def wandb_in_tmp(tmp_path, monkeypatch):
    """wandb offline with every folder it writes inside tmp_path; no network is touched."""
    for var, sub in (("WANDB_DIR", "wb"), ("WANDB_CONFIG_DIR", "wb_config"), ("WANDB_CACHE_DIR", "wb_cache"),
                     ("WANDB_DATA_DIR", "wb_data"), ("WANDB_ARTIFACT_DIR", "wb_artifacts")):
        monkeypatch.setenv(var, str(tmp_path / sub))
    monkeypatch.setenv("WANDB_MODE", "offline")
    monkeypatch.delenv("WANDB_API_KEY", raising=False)
    return pytest.importorskip("wandb")


def test_wandb_offline_writes_local_run(tmp_path, wandb_in_tmp):
    run_dir = tmp_path / "run"
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)  # a working wandb must not fall back
        with MetricsLogger(run_dir, backend="wandb", wandb={"project": "test", "name": "t", "config": {"lr": 1e-3}},
                           resume_rows=[{"step": 0, "reward": 0.5}]) as log:
            assert log._wandb_run is not None
            log.log({"reward": 1.0}, step=1)
    offline = list((run_dir / "wandb").glob("offline-run-*"))
    assert len(offline) == 1 and list(offline[0].glob("run-*.wandb"))
    assert [r["step"] for r in read_metrics(run_dir / "metrics.csv")] == [0, 1]


def test_wandb_init_failure_only_warns(tmp_path, wandb_in_tmp, monkeypatch):
    def broken_init(**kwargs):
        raise ConnectionError("no route to host")

    monkeypatch.setattr(wandb_in_tmp, "init", broken_init)
    with pytest.warns(UserWarning, match="wandb init failed.*no route to host") as caught:
        log = MetricsLogger(tmp_path, backend="wandb", wandb={"mode": "online"})
    log.log({"reward": 1.0}, step=0)
    log.close()
    assert len(caught) == 1
    assert read_metrics(tmp_path / "metrics.csv") == [{"step": 0, "reward": 1.0}]


def test_wandb_log_failure_warns_once_and_keeps_csv(tmp_path, wandb_in_tmp, monkeypatch):
    class FlakyRun:
        def log(self, data, step):
            raise RuntimeError("service died")

        def finish(self):
            raise AssertionError("finish is not called on a run that already failed")

    monkeypatch.setattr(wandb_in_tmp, "init", lambda **kw: FlakyRun())
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        log = MetricsLogger(tmp_path, backend="wandb")
        for step in range(3):
            log.log({"reward": float(step)}, step=step)
        log.close()
    assert [str(w.message)[:16] for w in caught] == ["wandb log failed"]
    assert len(read_metrics(tmp_path / "metrics.csv")) == 3


def test_wandb_not_installed_only_warns(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "wandb", None)  # makes `import wandb` raise ImportError
    with pytest.warns(UserWarning, match="wandb init failed"):
        log = MetricsLogger(tmp_path, backend="wandb", wandb={"mode": "offline"})
    log.log({"x": 1}, step=0)
    assert (tmp_path / "metrics.csv").read_text() == "step,x\n0,1\n"
