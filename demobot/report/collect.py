"""Find the jobs of a sweep folder, or of a plain outputs folder, and read what each one left behind.

Layouts (hydra.run.dir / hydra.sweep.subdir of conf/config.yaml):
  sweep:    <sweep>/<task>/<ablation>/seed<N>/                 one folder per job
  outputs:  <outputs>/<task>/<ablation>/seed<N>/<timestamp>/   single runs; the newest run with results counts
"""
from __future__ import annotations

import csv
import json
import re
from dataclasses import dataclass, field
from pathlib import Path

from omegaconf import OmegaConf

from demobot.errors import DemoBotError
from demobot.utils.io import FAILED

METRICS, EVAL, TRAIN_SUMMARY, VIDEO = "metrics.csv", "eval.json", "train_summary.json", "rollout.mp4"
# a folder with any of these is a job's folder (a job that failed at once has only .hydra/ and FAILED)
MARKERS = (METRICS, EVAL, TRAIN_SUMMARY, FAILED, ".hydra", "summary.json")
SEED_DIR = re.compile(r"seed(\d+)")
COLUMNS = ("iteration", "env_steps", "subgoals_reached", "success_rate")


@dataclass
class Job:
    task: str
    ablation: str
    seed: int
    dir: Path
    rows: list = field(default_factory=list)  # metrics.csv, one dict per training iteration
    eval: dict | None = None                  # eval.json
    train_summary: dict | None = None         # train_summary.json (written when training ends)
    failed: str | None = None                 # FAILED's first line: why the job failed
    trains: bool = True                       # False for prior_only (train.enabled=false): no metrics expected
    video: Path | None = None
    problems: list = field(default_factory=list)  # files present but unreadable
    older_runs: int = 0                       # outputs layout: runs of this seed not taken

    @property
    def key(self) -> tuple:
        return self.task, self.ablation, self.seed

    @property
    def iterations(self) -> int:
        return int(self.rows[-1].get("iteration", len(self.rows))) if self.rows else 0

    @property
    def env_steps(self) -> int:
        return int(self.rows[-1].get("env_steps", 0)) if self.rows else 0


def find_jobs(root) -> list[Job]:
    """Every job under ``root``, sorted by task, ablation, seed; a one-line error when there is none."""
    root = Path(root)
    if not root.is_dir():
        raise DemoBotError(f"{root}: no such folder (give a sweep folder, e.g. outputs/multirun/<time>)")
    jobs = []
    for seed_dir in sorted(root.glob("*/*/seed*")):
        m = SEED_DIR.fullmatch(seed_dir.name)
        if not m or not seed_dir.is_dir() or any(p.startswith(".") for p in seed_dir.relative_to(root).parts):
            continue
        run, older = _pick_run(seed_dir)
        if run is not None:
            jobs.append(read_job(run, seed_dir.parent.parent.name, seed_dir.parent.name, int(m.group(1)), older))
    if not jobs:
        raise DemoBotError(f"{root}: no jobs here (expected <task>/<ablation>/seed<N>/ folders holding "
                           f"{METRICS}, {EVAL} or .hydra/, as `python -m demobot -m ...` writes them)")
    return sorted(jobs, key=lambda j: j.key)


def _is_job(folder: Path) -> bool:
    return any((folder / m).exists() for m in MARKERS)


def _pick_run(seed_dir: Path) -> tuple[Path | None, int]:
    """The job folder of one seed: the seed folder itself (sweep), or its newest timestamped run with results."""
    if _is_job(seed_dir):
        return seed_dir, 0
    runs = sorted(d for d in seed_dir.iterdir() if d.is_dir() and _is_job(d))  # %Y%m%d-%H%M%S sorts by time
    if not runs:
        return None, 0
    # a later `stage=scene` run must not hide the training run of the same seed
    with_results = [d for d in runs if (d / METRICS).is_file() or (d / EVAL).is_file()]
    return (with_results or runs)[-1], len(runs) - 1


def read_job(folder: Path, task: str, ablation: str, seed: int, older_runs: int = 0) -> Job:
    job = Job(task, ablation, seed, folder, older_runs=older_runs)
    try:
        job.rows = read_columns(folder / METRICS)
    except (OSError, ValueError, csv.Error) as e:
        job.problems.append(f"{METRICS} unreadable ({e})")
    job.eval = _read_json(job, EVAL)
    job.train_summary = _read_json(job, TRAIN_SUMMARY)
    if (folder / FAILED).is_file():
        lines = (folder / FAILED).read_text(errors="replace").strip().splitlines()
        job.failed = lines[0] if lines else "failed (empty FAILED file)"
    job.trains = _trains(job)
    video = folder / VIDEO
    if not video.is_file() and job.eval and job.eval.get("video"):
        video = Path(job.eval["video"])  # written as an absolute path; stale if the sweep was moved
    job.video = video if video.is_file() else None
    return job


def read_columns(path: Path, columns=COLUMNS) -> list[dict]:
    """The rows of a metrics.csv (demobot.rl.logger's format), only the columns the report uses, as floats.

    demobot.rl.logger.read_metrics parses every column (about 1 s per 5,000 iterations on this machine),
    which a report over a whole sweep, rebuilt while it runs, would pay for every job.
    """
    if not path.is_file():
        return []
    with path.open(newline="") as f:
        reader = csv.reader(f)
        header = next(reader, [])
        idx = {c: header.index(c) for c in columns if c in header}
        return [{c: float(r[i]) for c, i in idx.items() if i < len(r) and r[i] != ""} for r in reader if r]


def _read_json(job: Job, name: str) -> dict | None:
    path = job.dir / name
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        job.problems.append(f"{name} unreadable ({e})")
        return None
    if not isinstance(data, dict):
        job.problems.append(f"{name} is not a JSON object")
        return None
    return data


def _trains(job: Job) -> bool:
    """Whether the job was meant to train: not prior_only (train.enabled=false in its ablation)."""
    if job.train_summary and job.train_summary.get("skipped"):
        return False
    cfg = job.dir / ".hydra" / "config.yaml"
    if cfg.is_file():
        try:
            enabled = OmegaConf.select(OmegaConf.load(cfg), "train.enabled", default=None)
            if enabled is not None:
                return bool(enabled)
        except Exception:  # noqa: BLE001 -- a damaged .hydra/config.yaml must not stop the report; fall back below
            pass
    return job.ablation != "prior_only"
