"""A run continued on another machine from its policy-only checkpoint (train.warm_start) goes on from the
saved optimizer, curricula and counters with fresh worlds, but for the curricula named in
train.warm_start_fresh_curricula, which start at their configured start; giving both it and train.resume is
an error, and so is a new run in a folder that holds another run's checkpoints."""
import subprocess
import sys

from demobot.rl.checkpoint import load_checkpoint, save_checkpoint
from tests.rl.test_resume import ROOT, _rows, _train


def _policy_file(run, iteration, out):
    """The policy-only copy of ``run``'s checkpoint at ``iteration`` (what a GPU call brings back)."""
    subprocess.run([sys.executable, "scripts/policy_checkpoint.py", run / f"checkpoints/ckpt_{iteration:06d}.pt", out],
                   cwd=ROOT, check=True, capture_output=True)
    return out


def _adam_steps(ckpt) -> int:
    return int(next(iter(load_checkpoint(ckpt)["ppo"]["optimizer"]["state"].values()))["step"])


def test_warm_start_continues_optimizer_curricula_and_counters(sync_processed, tmp_path):
    _train(sync_processed, tmp_path / "first", "train.iterations=2")
    slim = _policy_file(tmp_path / "first", 2, tmp_path / "policy.pt")
    assert load_checkpoint(slim)["policy_only"] and "td" not in load_checkpoint(slim)

    _train(sync_processed, tmp_path / "moved", "train.iterations=3", f"train.warm_start={slim}")
    rows = _rows(tmp_path / "moved")
    assert [int(r["iteration"]) for r in rows] == [3]
    per_iter = int(_rows(tmp_path / "first")[0]["env_steps"])
    assert int(rows[0]["env_steps"]) == 3 * per_iter
    # Adam's step count goes on from the saved one: one more iteration's minibatch steps, not a fresh count
    first, moved = _adam_steps(tmp_path / "first/checkpoints/ckpt_000002.pt"), _adam_steps(
        tmp_path / "moved/checkpoints/ckpt_000003.pt")
    assert first > 0 and moved == first + first // 2
    saved = load_checkpoint(slim)["env"]["curricula"]
    again = load_checkpoint(tmp_path / "moved/checkpoints/ckpt_000003.pt")["env"]["curricula"]
    assert saved.keys() == again.keys() and saved  # every curriculum came across
    # and none judges the fresh worlds' first iterations: train.warm_start_hold (45) less the one run here
    held = {k: c["wait"] for k, c in again.items() if "wait" in c}
    assert "goal_threshold" in held and held == {k: 44 for k, c in saved.items() if "wait" in c}


def _goal_delta(ckpt) -> float:
    return load_checkpoint(ckpt)["env"]["curricula"]["goal_threshold"]["delta"]


def test_warm_start_fresh_curricula_restart_at_their_configured_start(sync_processed, tmp_path):
    _train(sync_processed, tmp_path / "first", "train.iterations=1")
    slim = _policy_file(tmp_path / "first", 1, tmp_path / "policy.pt")
    state = load_checkpoint(slim)
    state["env"]["curricula"]["goal_threshold"]["delta"] = 0.05  # as if the curriculum had tightened to 5 cm
    save_checkpoint(slim, state)
    # two worlds end no goal segment in one iteration, so neither threshold moves after the warm start
    _train(sync_processed, tmp_path / "kept", "train.iterations=2", f"train.warm_start={slim}",
           "curriculum.goal_threshold.start=0.4")
    assert _goal_delta(tmp_path / "kept/checkpoints/ckpt_000002.pt") == 0.05
    # and the log says which thresholds came across, so an ignored start is not a surprise
    assert "carried thresholds" in (log := (tmp_path / "kept/app.log").read_text()) and "delta_goal=0.05" in log
    _train(sync_processed, tmp_path / "fresh", "train.iterations=2", f"train.warm_start={slim}",
           "curriculum.goal_threshold.start=0.4", "train.warm_start_fresh_curricula=[goal_threshold]")
    assert _goal_delta(tmp_path / "fresh/checkpoints/ckpt_000002.pt") == 0.4


def test_resume_and_warm_start_together_is_a_one_line_error(sync_processed, tmp_path):
    _train(sync_processed, tmp_path / "first", "train.iterations=1")
    slim = _policy_file(tmp_path / "first", 1, tmp_path / "policy.pt")

    def last_error_line(*continue_from, run=tmp_path / "run"):
        args = [sys.executable, "-m", "demobot", "+task=sync", "stage=train", "sim=mujoco",
                f"train.processed={sync_processed}", "train.num_envs=1", "train.iterations=2", *continue_from,
                f"hydra.run.dir={run}"]
        p = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
        assert p.returncode == 2
        return p.stderr.strip().splitlines()[-1]

    last = last_error_line(f"train.resume={tmp_path / 'first'}", f"train.warm_start={slim}")
    assert last.startswith("demobot: error:") and "train.warm_start" in last
    # and a policy-only file given to train.resume says what to do instead
    assert "train.warm_start=<file>" in last_error_line(f"train.resume={slim}")
    # a fresh curriculum the run does not have is named in the error
    last = last_error_line(f"train.warm_start={slim}", "train.warm_start_fresh_curricula=[goal_treshold]")
    assert "train.warm_start_fresh_curricula" in last and "goal_treshold" in last
    # a fresh run or a warm start in a folder that holds another run's checkpoints would prune them by
    # iteration (an async warm start at iteration 283 lost its own to sync's 9,322): refused, folder untouched
    first = tmp_path / "first"
    for extra in ((), (f"train.warm_start={slim}",)):
        last = last_error_line(*extra, run=first)
        assert last.startswith("demobot: error:") and f"hydra.run.dir={first}" in last and "train.resume=" in last
    assert sorted(p.name for p in (first / "checkpoints").iterdir()) == ["ckpt_000001.pt"]
