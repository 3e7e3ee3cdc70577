"""`python -m demobot.report` on a synthetic sweep folder: files, hand-computed numbers, what is missing."""
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from demobot.errors import DemoBotError
from demobot.report import build_report
from demobot.rl.logger import MetricsLogger
from demobot.utils.io import write_json

ROOT = Path(__file__).resolve().parents[2]
NAN = math.nan
SUB_GOALS = {"sync": 3, "async": 4}

# sub-goals reached per iteration (env_steps = 100 * iteration); NaN = no episode ended that iteration
CURVES = {
    ("sync", "none", 0): [NAN, 0, 1, 1, 2, 2, 3, 3],
    ("sync", "none", 1): [0, NAN, 1, 2, 2, 3, 3, 3],
    ("sync", "no_prior", 0): [0, 0, 0, 0, 0, 0, 0, 0],
    ("sync", "no_prior", 1): [0, 0, 0, 0, 0, 0],  # behind: 6 of 8 iterations
    ("sync", "no_reset", 0): [0, 0, 1, 1, 1, 1, 1, 1],
    ("sync", "no_reset", 1): [0, 1, 1, 1, 2, 2, 2, 2],  # no eval.json
    ("async", "none", 0): [0, 1, 2, 3, 4, 4, 4, 4],
    ("async", "none", 1): [0, 1, 1, 2, 3, 4, 4, 4],
    ("async", "no_prior", 0): [0, 0, 0, 0, 0, 0, 0, 0],
    ("async", "no_prior", 1): [0, 0, 0, 0, 0, 0, 0, 1],
    ("async", "no_reset", 0): [0, 1, 1, 2, 2, 2, 2, 2],
    ("async", "rl_only", 0): [0, 0, 0, 0, 0, 0, 1, 1],
}
EVALS = {  # eval.json subgoals_reached_mean
    ("sync", "none", 0): 3.0, ("sync", "none", 1): 2.0, ("sync", "no_prior", 0): 0.0, ("sync", "no_prior", 1): 0.0,
    ("sync", "no_reset", 0): 1.0, ("sync", "prior_only", 0): 0.0, ("sync", "prior_only", 1): 1.0,
    ("async", "none", 0): 4.0, ("async", "none", 1): 4.0, ("async", "no_prior", 0): 0.0,
    ("async", "no_prior", 1): 1.0, ("async", "no_reset", 0): 2.0, ("async", "rl_only", 0): 1.0,
    ("async", "prior_only", 0): 0.0, ("async", "prior_only", 1): 0.0,
}


def job_dir(root, task, ablation, seed):
    return root / task / ablation / f"seed{seed}"


def write_job(d: Path, task, curve=None, eval_mean=None, video=False):
    (d / ".hydra").mkdir(parents=True, exist_ok=True)
    if curve is not None:
        with MetricsLogger(d) as log:  # the trainer's own CSV writer
            for i, y in enumerate(curve, 1):
                log.log({"iteration": i, "env_steps": 100 * i, "subgoals_reached": y, "success_rate": 0.0}, step=i)
        write_json(d / "train_summary.json", {"stage": "train", "iterations": len(curve)})
    else:
        write_json(d / "train_summary.json", {"stage": "train", "skipped": "train.enabled=false"})
    if eval_mean is not None:
        if video:
            (d / "rollout.mp4").write_bytes(b"\0")
        write_json(d / "eval.json", {"task": task, "subgoals_reached_mean": eval_mean, "subgoals_reached_std": 0.5,
                                     "success_rate": float(eval_mean == SUB_GOALS[task]), "sub_goals": SUB_GOALS[task],
                                     "episodes": 20, "video": str(d / "rollout.mp4") if video else None,
                                     "policy": "ckpt"})


@pytest.fixture
def sweep(tmp_path):
    root = tmp_path / "sweep"
    for key in sorted(set(CURVES) | set(EVALS)):
        write_job(job_dir(root, *key), key[0], CURVES.get(key), EVALS.get(key), video=key == ("sync", "none", 0))
    failed = job_dir(root, "async", "no_reset", 1)  # failed at once: .hydra/ and FAILED only
    (failed / ".hydra").mkdir(parents=True)
    (failed / "FAILED").write_text("stage=train: ConfigError: unknown actuator plug-in 'warp_drive'\n")
    (root / "multirun.yaml").write_text(  # what Hydra writes; no_clip never started
        "seed: 0\nhydra:\n  overrides:\n    task:\n    - +task=sync,async\n"
        "    - ablation=none,no_prior,no_reset,no_clip\n    - seed=0,1\n  runtime:\n    choices:\n      ablation: none\n")
    return root


def test_report_files_numbers_and_missing(sweep):
    r = build_report(sweep, smooth=1, last=3)
    out = sweep / "report"
    for name in ("figure6.png", "table3.png", "ablations_sync.png", "ablations_async.png", "report.md", "report.json"):
        assert (out / name).is_file() and (out / name).stat().st_size > 100, name
    assert (out / "figure6.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert json.loads((out / "report.json").read_text())["table3"] == r["table3"]  # strict JSON (NaN -> null)

    # table 3: mean over seeds of eval sub-goals / N; RL-only falls back to no_prior where rl_only has no run
    t3 = r["table3"]
    assert t3["sync"]["Motion prior+RL (Ours)"]["text"] == "2.5/3"        # (3 + 2) / 2
    assert t3["sync"]["Motion prior-only"]["text"] == "0.5/3"             # (0 + 1) / 2
    assert t3["sync"]["RL-only"] == {**t3["sync"]["RL-only"], "text": "0/3", "ablation": "no_prior", "stand_in": True}
    assert t3["async"]["RL-only"]["text"] == "1/4" and not t3["async"]["RL-only"]["stand_in"]
    assert t3["async"]["Motion prior+RL (Ours)"]["text"] == "4/4"
    md = (out / "report.md").read_text()
    assert "| **Motion prior+RL (Ours)** | **2.5/3** | **4/4** |" in md
    assert "| RL-only | 0/3 * | 1/4 |" in md and "no `rl_only` run evaluated; the `no_prior` run is shown" in md

    # per-ablation: final = mean of each seed's last 3 finite iterations, then mean +- std over seeds
    a = r["ablations"]["sync"]["none"]
    assert a["final"]["mean"] == pytest.approx((8 / 3 + 3) / 2) and a["final"]["std"] == pytest.approx(1 / 6)
    assert a["eval"]["mean"] == 2.5 and a["eval"]["std"] == 0.5
    # seed-mean curve on the union of env steps (seed 0 starts at 200, seed 1 skips 200 -> interpolated 0.5)
    assert a["curve"]["env_steps"][:3] == [100, 200, 300] and a["curve"]["mean"][:3] == pytest.approx([0, 0.25, 1])
    assert a["curve"]["n_seeds"][:2] == [1, 2]
    assert a["steps_to"] == {"1": 300, "2": 500, "3": 700}
    assert r["ablations"]["sync"]["no_prior"]["steps_to"] == {"1": None, "2": None, "3": None}
    assert "| none | Ours (full) | 2/2 | 2.83 ± 0.17 | 2.50 ± 0.50 | 50 % | 800 | 300 | 500 | 700 |" in md
    assert "| no_prior | w/o motion prior | 2/2 | 0.00 ± 0.00 | 0.00 ± 0.00 | 0 % | 800 | — | — | — |" in md
    # the failed job counts nowhere: async/no_reset has seed 0 only
    assert r["ablations"]["async"]["no_reset"]["seeds_trained"] == [0]
    assert r["ablations"]["async"]["no_reset"]["final"]["mean"] == 2.0

    missing = {(m["task"], m["ablation"], m["seed"]): "; ".join(m["why"]) for m in r["missing"]}
    assert missing[("async", "no_reset", 1)].startswith("failed: stage=train: ConfigError: unknown actuator")
    assert missing[("sync", "no_reset", 1)] == "no eval.json (run stage=eval on the sweep)"
    assert missing[("sync", "no_prior", 1)] == "fewer iterations than the others: 6 of 8"
    for task in ("sync", "async"):
        for seed in (0, 1):
            assert missing[(task, "no_clip", seed)] == "not started (no job folder yet)"
    assert len(missing) == 3 + 4
    assert "| async | no_reset | 1 | ../async/no_reset/seed1 | failed: stage=train: ConfigError" in md
    assert "[rollout.mp4](../sync/none/seed0/rollout.mp4)" in md


def test_figure_uses_the_report_colours(sweep, tmp_path):
    from matplotlib.image import imread

    build_report(sweep, out=tmp_path / "r")
    img = (imread(tmp_path / "r" / "figure6.png")[..., :3] * 255).round()
    for hex_colour in ("#F0434F", "#538AE5", "#5BC5DB"):  # wandb red (ours), blue (no_prior), cyan (no_reset)
        rgb = np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)])
        assert (np.abs(img - rgb).max(-1) <= 2).sum() > 50, hex_colour


def test_outputs_folder_takes_the_newest_run_with_results(tmp_path):
    seed = tmp_path / "outputs" / "sync" / "none" / "seed0"
    write_job(seed / "20260101-100000", "sync", [0, 1], 1.0)
    write_job(seed / "20260102-100000", "sync", [0, 1, 2, 3], 3.0)
    (seed / "20260103-100000" / ".hydra").mkdir(parents=True)  # a later stage=scene run: no results
    (seed / "20260103-100000" / "summary.json").write_text("{}")
    (tmp_path / "outputs" / "demos" / "sync").mkdir(parents=True)  # not jobs
    r = build_report(tmp_path / "outputs", smooth=1, last=1)
    assert [Path(j["dir"]).name for j in r["jobs"]] == ["20260102-100000"]
    assert r["table3"]["sync"]["Motion prior+RL (Ours)"]["text"] == "3/3"
    assert any("2 older runs ignored" in n for n in r["notes"])


def test_a_folder_without_jobs_is_a_one_line_error(tmp_path):
    with pytest.raises(DemoBotError, match="no jobs here"):
        build_report(tmp_path)
    p = subprocess.run([sys.executable, "-m", "demobot.report", str(tmp_path / "nope")], cwd=ROOT,
                       capture_output=True, text=True)
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert p.stderr.strip() == f"demobot.report: error: {tmp_path / 'nope'}: no such folder (give a sweep folder, " \
                               "e.g. outputs/multirun/<time>)"


def test_cli_writes_to_out_and_strict_fails_on_missing(sweep, tmp_path):
    p = subprocess.run([sys.executable, "-m", "demobot.report", str(sweep), "--out", str(tmp_path / "o"), "--strict"],
                       cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 1, p.stderr
    assert (tmp_path / "o" / "report.md").is_file()
    assert "7 missing or incomplete" in p.stdout and "missing: sync/no_reset/seed1: no eval.json" in p.stdout


def test_the_report_reads_metrics_as_the_logger_does(sweep):
    from demobot.report.collect import COLUMNS, read_columns
    from demobot.rl.logger import read_metrics

    path = job_dir(sweep, "sync", "none", 0) / "metrics.csv"
    fast, full = read_columns(path), read_metrics(path)
    assert len(fast) == len(full) == 8
    for a, b in zip(fast, full):
        assert set(a) == set(COLUMNS) and np.allclose([a[c] for c in COLUMNS], [b[c] for c in COLUMNS], equal_nan=True)


def test_time_boxed_job_with_fewer_iterations_is_not_behind(sweep):
    # a sweep given the same train.time_limit_s per job: a slower job ends with fewer iterations, complete
    d = job_dir(sweep, "sync", "no_prior", 1)
    write_json(d / "train_summary.json", {"stage": "train", "iterations": 6, "stopped": "train.time_limit_s=300"})
    missing = {(m["task"], m["ablation"], m["seed"]) for m in build_report(sweep, smooth=1, last=3)["missing"]}
    assert ("sync", "no_prior", 1) not in missing and ("sync", "no_reset", 1) in missing
