"""Stages demo -> process end to end on a tiny synthetic sync demo: the artifact and the measured report."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from demobot.pipeline.artifact import ArtifactError, load_processed

ROOT = Path(__file__).resolve().parents[1]
TINY_DEMO = ("demo.script_overrides={durations: {start: 0.2, reach: 0.4, grasp_and_lift: 0.6, goal: 0.4, hold: 0.1}"
             "}")  # at the default 640x480 camera
TINY_RL = ["sim=mujoco", "train.num_envs=2", "train.iterations=2", "train.checkpoint_every=1",
           "ppo.num_mini_batches=4", "eval.episodes=2"]


@pytest.fixture(scope="module")
def processed(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("p")
    args = [sys.executable, "-m", "demobot", "+task=sync", "stage=all", f"demo.dir={tmp}/demo", TINY_DEMO,
            f"process.out_dir={tmp}/processed", f"hydra.run.dir={tmp}/run", *TINY_RL]
    p = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-3000:]
    summary = json.loads((tmp / "run" / "summary.json").read_text())
    return tmp, summary, args


def test_stage_all_writes_the_artifact_and_report(processed):
    tmp, summary, _ = processed
    proc = summary["process"]
    art = Path(proc["artifact"])
    for f in ("processed.json", "processed.npz", "process_report.md", "process_report.json", "mano_overlay.png",
              "object_tracks.png", "retarget_figure.png"):
        assert (art / f).is_file(), f
    assert (art / "retarget_figure.png").stat().st_size > 20_000  # 2 hands x 4 keyframes of 3D skeletons
    assert "retarget_figure.png" in (art / "process_report.md").read_text()
    meta, arrays = load_processed(art, task="sync")
    assert [s["label"] for s in meta["segments"]] == ["reach", "lift", "align", "pre_insert", "insert"]
    assert arrays["q"].shape == (proc["num_frames"], 46) and np.isfinite(arrays["q"]).all()
    assert meta["provenance"]["plugins"]["hand_estimator"]["name"] == "synthetic"
    assert meta["report"]["hand_layer"] == {"left": "open_skeleton", "right": "open_skeleton"}


def test_report_measures_every_stage_against_ground_truth(processed):
    rep = processed[1]["process"]["report"]
    for h in rep["hands"].values():
        assert h["joint_err_before_mm"] > 100 and h["joint_err_after_mm"] < 10
    axis = rep["peg_hole_axis"]
    assert axis["after_refinement"]["angle_deg"] < axis["before_refinement"]["angle_deg"]
    for r in rep["robots"].values():
        assert all(e < 10 for e in r["retarget_tip_err_mm"])  # thumb, index, middle, ring (thumb 6-8 mm measured)
        assert r["ik_pos_err_mm_reachable"] < 1.0 and r["ik_unreachable_frames"] < 0.2 * rep["num_frames"]
    assert set(rep["time_s"]) >= {"alignment", "object_estimation", "retargeting", "arm_ik", "total"}


def test_report_measures_the_arm_motion_in_the_scene(processed):
    rep = processed[1]["process"]["report"]
    for r in rep["robots"].values():
        assert 0 <= r["arm_collision_frames"] <= rep["num_frames"] and r["max_penetration_mm"] >= 0
        assert r["max_joint_step_rad"] >= 0 and r["q0_distance_from_home_rad"] >= 0
        assert r["ik_pos_err_mm_max"] >= r["ik_pos_err_mm_reachable"]


def test_collision_aware_ik_starts_nearer_home_steps_less_and_keeps_the_arms_clear(processed):
    tmp, summary, args = processed
    args = [a.replace("stage=all", "stage=process").replace(f"{tmp}/processed", f"{tmp}/processed_collision")
            .replace(f"{tmp}/run", f"{tmp}/run_collision") for a in args] + ["arm_ik=dls_collision"]
    p = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-2000:]
    new = json.loads((tmp / "run_collision" / "summary.json").read_text())["report"]["robots"]
    old = summary["process"]["report"]["robots"]
    for name, r in new.items():
        assert r["max_penetration_mm"] < 5 and r["max_joint_step_rad"] <= 0.3 + 1e-6
        assert r["q0_distance_from_home_rad"] <= old[name]["q0_distance_from_home_rad"] + 1e-3
        assert r["ik_pos_err_mm_reachable"] < 1.0
        assert r["ik_unreachable_frames"] <= old[name]["ik_unreachable_frames"]


def test_rerun_reuses_the_cached_artifact_and_wrong_task_is_refused(processed):
    tmp, summary, args = processed
    p = subprocess.run([a.replace("stage=all", "stage=process") for a in args], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-2000:]
    assert json.loads((tmp / "run" / "summary.json").read_text())["cached"]
    with pytest.raises(ArtifactError, match="processed for task 'sync', not 'async'"):
        load_processed(summary["process"]["artifact"], task="async")
    # the demo folder no longer matches the task's script (here: a longer final hold): refused, not reused
    stale = [a.replace("stage=all", "stage=process").replace("hold: 0.1", "hold: 0.2") for a in args]
    p = subprocess.run(stale, cwd=ROOT, capture_output=True, text=True)
    assert p.returncode != 0 and "generated from another demo script of task 'sync'" in p.stderr


def test_stage_all_trains_checkpoints_evaluates_renders_and_exports(processed):
    tmp, summary, _ = processed
    run = tmp / "run"
    train, ev = summary["train"], summary["eval"]
    assert train["iterations"] == 2 and train["env_steps"] == 2 * 2 * 24
    rows = (run / "metrics.csv").read_text().splitlines()
    assert len(rows) == 3 and "subgoals_reached" in rows[0] and "reward/reach" in rows[0]
    assert sorted(p.name for p in (run / "checkpoints").glob("*.pt")) == ["ckpt_000001.pt", "ckpt_000002.pt"]
    assert ev["episodes"] == 2 and 0 <= ev["subgoals_reached_mean"] <= 5 and ev["policy"].endswith("ckpt_000002.pt")
    assert "reach_success_rate" in rows[0] and "goal_success_rate" in rows[0]
    assert (run / "eval.md").is_file() and (run / "rollout.mp4").stat().st_size > 10_000
    for f in ("policy.ts", "policy.onnx", "policy.json"):
        assert (run / "policy" / f).is_file(), f
    assert train["export"]["torchscript_max_err"] < 1e-5


def test_standalone_eval_loads_a_named_run_and_refuses_to_guess(processed):
    tmp, _, args = processed
    base = [a for a in args if not a.startswith(("stage=", "hydra.run.dir="))]
    ok = subprocess.run(base + ["stage=eval", f"eval.checkpoint={tmp}/run", f"hydra.run.dir={tmp}/eval_named",
                                "eval.video=false"], cwd=ROOT, capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr[-2000:]
    named = json.loads((tmp / "eval_named" / "eval.json").read_text())
    assert named["policy"].endswith("ckpt_000002.pt")
    # eval.thresholds=final (default): sub-goals count at the curricula's ends, not where training got to
    assert named["thresholds"]["delta_goal"] == pytest.approx(0.002)
    # alone, stage=eval looks for this task/ablation/seed's runs (train.resume_search): none under an empty cwd
    bad = subprocess.run(base + ["stage=eval", f"hydra.run.dir={tmp}/eval_none", f"train.resume_search=[{tmp}/nothing/*]"],
                         cwd=ROOT, capture_output=True, text=True)
    assert bad.returncode != 0 and "eval.checkpoint=auto: no checkpoint" in bad.stderr
    assert not (tmp / "eval_none" / "eval.json").exists()


@pytest.mark.parametrize("task", ["async", "single_one_step", "single_multi_step"])
def test_every_other_task_demo_and_process_end_to_end(tmp_path, task):
    """Stage demo then stage process on a tiny demo of each remaining task: an artifact with one segment
    per sub-goal and the measured report (the sync task is covered above)."""
    common = [sys.executable, "-m", "demobot", f"+task={task}", TINY_DEMO, f"demo.dir={tmp_path}/demo"]
    for extra in (["stage=demo", f"hydra.run.dir={tmp_path}/run_demo"],
                  ["stage=process", f"process.demo_dir={tmp_path}/demo", f"process.out_dir={tmp_path}/processed",
                   f"hydra.run.dir={tmp_path}/run_process"]):
        p = subprocess.run(common + extra, cwd=ROOT, capture_output=True, text=True)
        assert p.returncode == 0, p.stderr[-3000:]
    summary = json.loads((tmp_path / "run_process" / "summary.json").read_text())
    meta, arrays = load_processed(summary["artifact"], task=task)
    from tests.conftest import task_config

    spec = task_config(task)
    assert [s["label"] for s in meta["segments"]] == [s["label"] for s in spec["segments"]]
    assert np.isfinite(arrays["q"]).all()
    rep = summary["report"]
    assert set(rep["robots"]) == {r["name"] for r in spec["robots"]}
    assert all(r["ik_pos_err_mm_reachable"] < 1.0 for r in rep["robots"].values())
    assert set(rep["grasp"]) == {f"{o['hand']}/{o['name']}" for o in spec["objects"] if o.get("hand")}
