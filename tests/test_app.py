"""`python -m demobot` end to end on tiny inputs, and its one-line errors on bad input."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TINY = ["stage=scene", "scene_check.num_worlds=2", "scene_check.steps=3", "sim=mujoco"]


def demobot(*args, tmp: Path, check=True):
    p = subprocess.run([sys.executable, "-m", "demobot", *args, f"hydra.run.dir={tmp}/run"], cwd=ROOT,
                       capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(p.stderr[-3000:])
    return p


@pytest.mark.parametrize("task", ["sync", "single_one_step"])
def test_scene_stage_runs_every_rl_plugin_together(task, tmp_path):
    demobot(f"+task={task}", "ablation=no_reset", *TINY, tmp=tmp_path)
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["task"] == task and summary["reset"] == "initial" and summary["sim"] == "mujoco"
    assert not summary["any_nan"] and summary["physics_steps"] == 2 * 3 * 4
    csv = (tmp_path / "run" / "scene_check.csv").read_text().splitlines()
    assert len(csv) == 4 and "reward/" in csv[0]


def test_output_folder_names_task_ablation_and_seed(tmp_path):
    env = {**__import__("os").environ, "PYTHONPATH": str(ROOT)}
    p = subprocess.run([sys.executable, "-m", "demobot", "+task=sync", "ablation=no_clip", "seed=3", *TINY],
                       cwd=tmp_path, capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr[-2000:]
    runs = list(tmp_path.glob("outputs/sync/no_clip/seed3/*/summary.json"))
    assert len(runs) == 1


def test_example_plugin_selected_from_the_command_line(tmp_path):
    demobot("+task=sync", *TINY, "plugins.modules=[plugins.lift_progress]", "+reward_term=lift_progress",
            tmp=tmp_path)
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert "lift_progress" in summary["reward_terms"]
    header = (tmp_path / "run" / "scene_check.csv").read_text().splitlines()[0]
    assert "reward/right/peg/lift_progress" in header


@pytest.mark.parametrize("args, msg", [
    (["+task=nosuchtask"], "Could not find 'task/nosuchtask'"),
    (["+task=sync", "ablation=nosuch"], "Could not find 'ablation/nosuch'"),
    (["+task=sync", "actuator.name=warp_drive"], "unknown actuator plug-in 'warp_drive': available ['dc_motor', 'ideal_pd']"),
    (["+task=sync", "task.objects.0.shape=blob"], "object 'base': unknown shape 'blob'"),
    (["+task=sync", "~task.robots"], "task 'sync' (conf/task): task plug-in 'assembly': missing parameter(s) ['robots']"),
    ([], "no task selected: add +task=<name>"),
])
def test_bad_input_is_one_clear_line_and_writes_no_result(args, msg, tmp_path):
    p = demobot(*args, *TINY, tmp=tmp_path, check=False)
    assert p.returncode != 0
    assert msg in p.stderr, p.stderr[-2000:]
    assert "Traceback" not in p.stderr
    assert not (tmp_path / "run" / "summary.json").exists()


def test_demo_stage_writes_once_then_reuses(tmp_path):
    args = ["+task=sync", "stage=demo", f"demo.dir={tmp_path}/demo",
            "demo.script_overrides={durations: {start: 0.1, reach: 0.2, grasp_and_lift: 0.3, goal: 0.2, hold: 0.1}, "
            "camera: {width: 160, height: 120, fy: 150.0, pos: [1.05, 0.0, 1.6], look_at: [-0.1, 0.0, 0.95]}}"]
    demobot(*args, tmp=tmp_path)
    first = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert not first["cached"] and [k[1] for k in first["keyframes"]] == ["reach", "lift", "align", "pre_insert", "insert"]
    demobot(*args, tmp=tmp_path)
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["cached"]
