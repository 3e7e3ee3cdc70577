"""Sweeps for real: a tiny Hydra multirun then the report, a failing job under each launcher, and two jobs
that start together sharing one demo and one processed artifact."""
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ENV = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
TINY_SCENE = ["stage=scene", "sim=mujoco", "scene_check.num_worlds=2", "scene_check.steps=3"]
# a short demo (about 30 frames at 160x120) for the demo-stage race
TINY_DEMO = ("demo.script_overrides={durations: {start: 0.1, reach: 0.2, grasp_and_lift: 0.3, goal: 0.2, hold: 0.1}, "
             "camera: {width: 160, height: 120, fy: 150.0, pos: [1.05, 0.0, 1.6], look_at: [-0.1, 0.0, 0.95]}}")


def demobot(*args, timeout=300):
    p = subprocess.run([sys.executable, "-m", "demobot", *args], cwd=ROOT, capture_output=True, text=True,
                       env=ENV, timeout=timeout)
    return p


def report(sweep):
    p = subprocess.run([sys.executable, "-m", "demobot.report", str(sweep)], cwd=ROOT, capture_output=True,
                       text=True, env=ENV, timeout=120)
    assert p.returncode == 0, p.stderr[-3000:]
    return json.loads((Path(sweep) / "report" / "report.json").read_text())


def test_tiny_sweep_with_joblib_then_the_report(sync_processed, tmp_path):
    """The issue's "done when": a real 2 ablations x 2 seeds sweep, two jobs at a time, then its report.

    env.segment_timeout/timeout_pad_s are cut so that episodes end (time out) within 2 iterations of 2 worlds:
    with the defaults no episode would end and the curves would be empty.
    """
    sweep = tmp_path / "sweep"
    t = time.perf_counter()
    p = demobot("-m", "+task=sync", "ablation=none,no_reset", "seed=0,1", "stage=train", "hydra/launcher=joblib",
                "hydra.launcher.n_jobs=2", "sim=mujoco", "train.num_envs=2", "train.iterations=2",
                "ppo.num_mini_batches=4", "train.export=false", "env.segment_timeout=0.5", "env.timeout_pad_s=0.1",
                f"train.processed={sync_processed}", f"hydra.sweep.dir={sweep}")
    assert p.returncode == 0, p.stderr[-3000:]
    print(f"sweep: {time.perf_counter() - t:.1f} s")
    for ablation in ("none", "no_reset"):
        for seed in (0, 1):
            assert (sweep / "sync" / ablation / f"seed{seed}" / "metrics.csv").is_file()
    r = report(sweep)
    for name in ("figure6.png", "table3.png", "ablations_sync.png", "report.md"):
        assert (sweep / "report" / name).stat().st_size > 1000, name
    assert {(j["ablation"], j["seed"]) for j in r["jobs"]} == {("none", 0), ("none", 1), ("no_reset", 0), ("no_reset", 1)}
    assert r["sub_goals"]["sync"] == 5  # from the processed demo (no eval ran)
    for ablation in ("none", "no_reset"):
        a = r["ablations"]["sync"][ablation]
        assert a["seeds_trained"] == [0, 1] and a["env_steps"] == 2 * 2 * 24
        assert a["curve"]["env_steps"] and min(a["curve"]["n_seeds"]) >= 1
    # stage=eval was not run: every job is listed as not evaluated, nothing else is missing
    assert sorted(m["why"] for m in r["missing"]) == [["no eval.json (run stage=eval on the sweep)"]] * 4
    assert all(c["text"] == "—" for c in r["table3"]["sync"].values())


@pytest.mark.parametrize("launcher, sweep_arg, failing", [
    ("basic", "scene_check.steps=abc,3", "stepsabc"),  # any exception: FAILED holds the traceback
    ("joblib", "actuator.name=warp_drive,ideal_pd", "warp_drive"),  # a DemoBotError, one line
    ("submitit_local", "actuator.name=warp_drive,ideal_pd", "warp_drive"),
])
def test_a_failing_job_does_not_stop_the_sweep(launcher, sweep_arg, failing, tmp_path):
    sweep = tmp_path / "sweep"
    key = sweep_arg.split("=")[0]
    prefix = "steps" if key == "scene_check.steps" else ""
    p = demobot("-m", "+task=sync", sweep_arg, *TINY_SCENE[:3], *([] if key == "scene_check.steps" else TINY_SCENE[3:]),
                f"hydra/launcher={launcher}", f"hydra.sweep.dir={sweep}",
                f"hydra.sweep.subdir=sync/{prefix}${{{key}}}/seed0")  # <task>/<ablation>/seed<N>: the report reads it
    assert p.returncode == 0, p.stderr[-3000:]
    jobs = {d.parent.name: d for d in sweep.glob("sync/*/seed0")}
    assert len(jobs) == 2
    failed = jobs.pop(failing)
    text = (failed / "FAILED").read_text()
    (ok,) = jobs.values()
    assert (ok / "summary.json").is_file() and not (ok / "FAILED").exists()  # the other job ran to the end
    if launcher == "basic":
        assert text.startswith("stage=scene: ValueError: invalid literal for int()") and "Traceback" in text
    else:
        assert text == "stage=scene: ConfigError: unknown actuator plug-in 'warp_drive': available " \
                       "['dc_motor', 'ideal_pd']\n"
    if launcher != "submitit_local":  # submitit keeps a job's stderr in <sweep>/.submitit/<id>/
        assert "demobot: job failed" in p.stderr
    missing = {m["ablation"]: m["why"] for m in report(sweep)["missing"]}
    assert missing[failing][0] == "failed: " + text.splitlines()[0]


def start(*args, run_dir):
    return subprocess.Popen([sys.executable, "-m", "demobot", *args, f"hydra.run.dir={run_dir}"], cwd=ROOT, env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def both(procs, run_dirs):
    for p in procs:
        _, err = p.communicate(timeout=300)
        assert p.returncode == 0, err[-3000:]
    return [json.loads((d / "summary.json").read_text()) for d in run_dirs]


def test_two_jobs_started_together_build_the_demo_and_the_artifact_once(tmp_path):
    """The jobs of a sweep share outputs/demos/<task> and outputs/processed/<task>/<hash>: two at once, one
    builds each, the other waits on the folder's lock and reuses it; no half-built folder is left."""
    from demobot.demo.format import open_demo
    from demobot.pipeline.artifact import load_processed

    demo, out = tmp_path / "demos" / "sync", tmp_path / "processed"
    runs = [tmp_path / "demo_a", tmp_path / "demo_b"]
    summaries = both([start("+task=sync", "stage=demo", f"demo.dir={demo}", TINY_DEMO, run_dir=d) for d in runs], runs)
    assert sorted(s["cached"] for s in summaries) == [False, True]  # one generated, the other reused it
    assert open_demo(demo).num_frames == summaries[0]["num_frames"]
    assert sorted(p.name for p in demo.parent.iterdir()) == ["sync", "sync.lock"]

    runs = [tmp_path / "process_a", tmp_path / "process_b"]
    # alignment.iters cut: the lock is under test here, not the fit
    summaries = both([start("+task=sync", "stage=process", f"process.demo_dir={demo}", f"process.out_dir={out}",
                            "alignment.iters=30", run_dir=d) for d in runs], runs)
    assert sorted(s["cached"] for s in summaries) == [False, True]
    assert summaries[0]["artifact"] == summaries[1]["artifact"]
    (art,) = [p for p in out.iterdir() if not p.name.endswith(".lock")]  # one artifact, no temporary sibling
    meta, arrays = load_processed(art, task="sync")
    assert len(arrays["q"]) == summaries[0]["num_frames"]
