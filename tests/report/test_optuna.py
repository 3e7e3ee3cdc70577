"""hydra/sweeper=ppo_optuna: two trials of a tiny training run, each maximising sub-goals reached."""
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]


def test_optuna_sweeps_ppo_parameters_against_the_training_objective(sync_processed, tmp_path):
    sweep = tmp_path / "optuna"
    args = [sys.executable, "-m", "demobot", "-m", "+task=sync", "stage=train", "hydra/sweeper=ppo_optuna",
            "hydra.sweeper.n_trials=2", "sim=mujoco", "train.num_envs=2", "train.iterations=2", "train.export=false",
            "env.segment_timeout=0.2", "env.timeout_pad_s=0.05", f"train.processed={sync_processed}",
            f"hydra.sweep.dir={sweep}", "hydra.sweep.subdir=trial${hydra.job.num}"]
    p = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-3000:]
    result = yaml.safe_load((sweep / "optimization_results.yaml").read_text())
    assert set(result["best_params"]) >= {"ppo.learning_rate", "ppo.desired_kl", "ppo.entropy_coef"}
    assert 0.0 <= result["best_value"] <= 5.0  # mean sub-goals reached of the best trial
    assert sorted(d.name for d in sweep.glob("trial*")) == ["trial0", "trial1"]
    for d in sweep.glob("trial*"):
        assert (d / "metrics.csv").is_file()
