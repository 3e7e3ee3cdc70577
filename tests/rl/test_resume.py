"""A training run SIGKILLed after a checkpoint and resumed logs the same metrics as one never interrupted."""
import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# columns that measure the machine, not the run
_TIMING = ("fps/",)


def _train(art, run_dir, *extra, wait=True):
    args = [sys.executable, "-m", "demobot", "+task=sync", "stage=train", "sim=mujoco", f"train.processed={art}",
            "train.num_envs=2", "train.iterations=4", "train.checkpoint_every=1", "train.export=false",
            "ppo.num_mini_batches=4", "reset.pos_noise=0.1", f"hydra.run.dir={run_dir}", *extra]
    if not wait:
        return subprocess.Popen(args, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    p = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-3000:]


def _rows(run_dir):
    with open(run_dir / "metrics.csv") as f:
        return [{k: v for k, v in r.items() if not k.startswith(_TIMING)} for r in csv.DictReader(f)]


def test_resume_after_sigkill_gives_the_same_metrics(sync_processed, tmp_path):
    _train(sync_processed, tmp_path / "whole")
    killed = tmp_path / "killed"
    proc = _train(sync_processed, killed, wait=False)
    deadline = time.time() + 300
    while not (killed / "checkpoints" / "ckpt_000002.pt").exists():
        assert proc.poll() is None, "the run ended before it could be killed"
        assert time.time() < deadline
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    _train(sync_processed, tmp_path / "resumed", f"train.resume={killed}")
    whole, resumed = _rows(tmp_path / "whole"), _rows(tmp_path / "resumed")
    assert len(whole) == len(resumed) == 4
    assert resumed == whole


def test_a_corrupt_checkpoint_is_a_one_line_error(sync_processed, tmp_path):
    bad = tmp_path / "ckpt_000001.pt"
    bad.write_bytes(b"PK\x03\x04 not a checkpoint")
    args = [sys.executable, "-m", "demobot", "+task=sync", "stage=train", "sim=mujoco", f"train.processed={sync_processed}",
            "train.num_envs=1", "train.iterations=1", f"train.resume={bad}", f"hydra.run.dir={tmp_path}/run"]
    p = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 2
    assert p.stderr.strip().splitlines()[-1].startswith("demobot: error:") and str(bad) in p.stderr


def test_a_time_limit_stops_with_a_checkpoint_and_the_summary_says_so(sync_processed, tmp_path):
    _train(sync_processed, tmp_path / "boxed", "train.time_limit_s=0")  # out of time after the first iteration
    summary = json.loads((tmp_path / "boxed" / "train_summary.json").read_text())
    assert summary["iterations"] == 1 and summary["stopped"] == "train.time_limit_s=0"
    assert (tmp_path / "boxed" / "checkpoints" / "ckpt_000001.pt").is_file()
