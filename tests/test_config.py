"""Every task x ablation composes (and lands where the sweep report looks); ablations switch exactly what they
name; the sweep launchers of conf/hydra/launcher compose."""
import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

ROOT = Path(__file__).resolve().parents[1]
TASKS = sorted(p.stem for p in (ROOT / "conf" / "task").glob("*.yaml"))
ABLATIONS = sorted(p.stem for p in (ROOT / "conf" / "ablation").glob("*.yaml"))


def cfg(*overrides, hydra=False):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        return compose("config", overrides=list(overrides), return_hydra_config=hydra)


def test_the_report_tasks_and_ablations_exist():
    assert set(TASKS) >= {"sync", "async", "single_one_step", "single_multi_step"}
    assert set(ABLATIONS) >= {"none", "no_prior", "no_clip", "no_pregrasp", "no_segment", "no_reset"}


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("ablation", ABLATIONS)
def test_every_task_ablation_pair_composes(task, ablation, builtin):
    from hydra.core.hydra_config import HydraConfig

    from demobot.tasks.registry import TASK

    c = cfg(f"+task={task}", f"ablation={ablation}", "seed=7", hydra=True)
    spec = TASK.build(dict(c.task))
    assert spec.robots and spec.objects and spec.segments
    hydra_cfg = HydraConfig.instance()
    before, hydra_cfg.cfg = hydra_cfg.cfg, None
    try:
        hydra_cfg.set_config(c)  # resolves ${hydra:runtime.choices.ablation}, as inside the app
        # a sweep job's folder, as demobot.report reads it: <sweep>/<task>/<ablation>/seed<N>
        assert c.hydra.sweep.subdir == f"{spec.task_name}/{ablation}/seed7"
        assert c.hydra.run.dir.startswith(f"outputs/{spec.task_name}/{ablation}/seed7/")
    finally:
        hydra_cfg.cfg = before  # later tests run outside a Hydra app


def test_ablations_switch_what_they_name():
    full = cfg("+task=sync")
    assert full.reset.name == "success_gated" and full.method.residual_clip == 0.25
    assert set(full.curriculum) == {"goal_threshold", "pre_grasp"}
    assert cfg("+task=sync", "ablation=no_reset").reset.name == "initial"
    assert cfg("+task=sync", "ablation=no_clip").method.residual_clip is None
    assert cfg("+task=sync", "ablation=no_prior").method.motion_prior is False
    assert cfg("+task=sync", "ablation=no_segment").method.temporal_segments is False
    assert set(cfg("+task=sync", "ablation=no_pregrasp").curriculum) == {"goal_threshold"}
    assert set(cfg("+task=sync", "+curriculum=reach_threshold").curriculum) == {"goal_threshold", "pre_grasp", "reach_threshold"}


def test_every_config_group_option_names_a_registered_plugin(builtin):
    from omegaconf import OmegaConf

    for kind, reg in builtin.REGISTRIES.items():
        folder = ROOT / "conf" / kind
        assert folder.is_dir(), f"no config group conf/{kind}"
        for f in folder.glob("*.yaml"):
            node = OmegaConf.load(f)
            entries = [node] if "name" in node else list(node.values())  # list-selected groups nest by name
            for e in entries:
                assert e.name in reg, f"conf/{kind}/{f.name} names unregistered plug-in '{e.name}'"


def test_cfg_job_prints_resolved_config_with_plain_reset():
    out = subprocess.run([sys.executable, "-m", "demobot", "+task=sync", "ablation=no_reset", "--cfg", "job"],
                         cwd=ROOT, capture_output=True, text=True, check=True).stdout
    assert "reset:\n  name: initial\n" in out
    assert "task_name: sync" in out


def test_registry_lists_every_kind():
    out = subprocess.run([sys.executable, "-m", "demobot.registry", "-m", "plugins.lift_progress"], cwd=ROOT,
                         capture_output=True, text=True, check=True).stdout
    for kind in ("hand_estimator", "object_estimator", "pose_refiner", "retargeter", "arm_ik", "segmenter", "sim",
                 "reset", "reward_term", "curriculum", "actuator", "task"):
        assert f"\n{kind}  (" in "\n" + out, kind
    assert "lift_progress" in out and "plugins.lift_progress.LiftProgress" in out


def test_sweep_launchers_compose():
    from hydra.utils import instantiate

    assert cfg("hydra/launcher=joblib", hydra=True).hydra.launcher.n_jobs == -1  # joblib's own: one job per core
    local = cfg("hydra/launcher=local", hydra=True).hydra.launcher
    assert local._target_.endswith("JoblibLauncher") and local.n_jobs == 2
    slurm = cfg("hydra/launcher=slurm", "hydra.launcher.partition=gpu", hydra=True).hydra.launcher
    assert slurm._target_.endswith("SlurmLauncher") and slurm.partition == "gpu" and slurm.gpus_per_node == 1
    assert slurm.setup == ["export MUJOCO_GL=egl"] and slurm.max_num_timeout == 0
    launcher = instantiate(slurm)  # submitting needs a cluster; building the launcher does not
    assert launcher.params["timeout_min"] == 720
    assert cfg("hydra/launcher=submitit_local", hydra=True).hydra.launcher._target_.endswith("LocalLauncher")
