"""Training metrics: always a CSV in the run folder, optionally Weights & Biases beside it.

The CSV is the record the report reads, so it never depends on wandb: any wandb failure (not installed,
no network, a bad key) costs one warning and the run goes on with the CSV alone.
"""
from __future__ import annotations

import csv
import io
import math
import netrc
import os
import warnings
from pathlib import Path
from urllib.parse import urlparse

from demobot.errors import ConfigError
from demobot.utils.io import write_atomic

BACKENDS = ("csv", "wandb")
WANDB_MODES = ("auto", "online", "offline", "disabled")
# wandb.init arguments a config may set; mode and dir are chosen here
WANDB_INIT_KEYS = ("project", "entity", "name", "group", "tags", "notes", "config", "id", "resume", "job_type")


class MetricsLogger:
    """Append one row of scalars per training iteration to ``run_dir/metrics.csv`` (and to wandb).

    Columns may appear later in training (e.g. a curriculum stage's metrics); the CSV is rewritten
    atomically with the union of columns, in the order first seen, so it is always complete and readable.
    ``resume_rows`` (from :func:`read_metrics`) start the CSV with an earlier run's history.
    """

    def __init__(self, run_dir, backend: str = "csv", wandb: dict | None = None,
                 resume_rows: list[dict] | None = None):
        if backend not in BACKENDS:
            raise ConfigError(f"logger.backend: '{backend}' is not one of {list(BACKENDS)}")
        self.run_dir = Path(run_dir)
        self.path = self.run_dir / "metrics.csv"
        self.rows: list[dict] = [dict(r) for r in resume_rows or []]
        self._columns: dict[str, None] = {}  # an ordered set
        for row in self.rows:
            self._columns.update(dict.fromkeys(row))
        self._wandb_run = None
        if backend == "wandb":
            mode = wandb_mode((wandb or {}).get("mode", "auto"))  # a bad mode is the user's error, not wandb's
            self._wandb_run = self._guard("init", lambda: _init_wandb(self.run_dir, wandb or {}, mode))
            if self._wandb_run is not None and not (wandb or {}).get("id"):
                # a new wandb run: replay the resumed history so its curves are whole
                for row in self.rows:
                    self._wandb_log(row)
        if self.rows:
            self._write()

    def log(self, row: dict, step: int) -> None:
        """Record ``row`` (name -> scalar; tensors and numpy scalars are fine) at iteration ``step``."""
        clean = {"step": int(step), **{k: _scalar(v) for k, v in row.items() if k != "step"}}
        self.rows.append(clean)
        self._columns.update(dict.fromkeys(clean))
        self._write()
        self._wandb_log(clean)

    def close(self) -> None:
        run, self._wandb_run = self._wandb_run, None
        if run is not None:
            self._guard("finish", run.finish)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _write(self) -> None:
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=list(self._columns), restval="", lineterminator="\n")
        writer.writeheader()
        writer.writerows(self.rows)
        write_atomic(self.path, buf.getvalue())

    def _wandb_log(self, row: dict) -> None:
        run = self._wandb_run
        if run is not None:
            data = {k: v for k, v in row.items() if k != "step"}
            self._guard("log", lambda: run.log(data, step=int(row["step"])))

    def _guard(self, what: str, fn):
        """Run a wandb call; on any failure warn once and carry on with the CSV only."""
        try:
            return fn()
        except Exception as e:  # noqa: BLE001 -- wandb can fail in any way (network, auth, service); none may stop training
            self._wandb_run = None
            warnings.warn(f"wandb {what} failed, logging to {self.path} only: {type(e).__name__}: {e}",
                          stacklevel=3)
            return None


def _scalar(v):
    """A plain Python number (or string) for the CSV: tensors and numpy scalars become floats/ints."""
    if hasattr(v, "item"):
        v = v.item()
    if isinstance(v, bool):
        return int(v)
    return v if isinstance(v, (int, float, str)) else float(v)


def wandb_mode(mode: str = "auto") -> str:
    """The wandb mode to run in; "auto" is online only when this user is logged in, else offline."""
    if mode not in WANDB_MODES:
        raise ConfigError(f"logger.wandb.mode: '{mode}' is not one of {list(WANDB_MODES)}")
    if mode != "auto":
        return mode
    if os.environ.get("WANDB_MODE"):  # the user's explicit choice for this shell
        return os.environ["WANDB_MODE"]
    return "online" if _logged_in() else "offline"


def _logged_in() -> bool:
    if os.environ.get("WANDB_API_KEY"):
        return True
    host = urlparse(os.environ.get("WANDB_BASE_URL", "https://api.wandb.ai")).hostname or "api.wandb.ai"
    try:
        return netrc.netrc(os.environ.get("NETRC")).authenticators(host) is not None
    except (OSError, netrc.NetrcParseError):
        return False  # no ~/.netrc, or one we cannot parse: not logged in as far as we can tell


def _init_wandb(run_dir: Path, cfg: dict, mode: str):
    os.environ.setdefault("WANDB_SILENT", "true")  # wandb otherwise prints banners into the training log
    import wandb

    kwargs = {k: cfg[k] for k in WANDB_INIT_KEYS if cfg.get(k) is not None}
    kwargs.setdefault("project", "demobot")
    run_dir.mkdir(parents=True, exist_ok=True)
    settings = wandb.Settings(console="off", silent=True, disable_git=True)
    return wandb.init(dir=str(run_dir), mode=mode, settings=settings, **kwargs)


def read_metrics(path, upto_step: int | None = None) -> list[dict]:
    """Rows of a metrics.csv (a missing file gives none): integers as int, other numbers as float, empty cells left out.

    ``upto_step`` keeps the rows at or before that step: on resume, the history up to the checkpoint.
    """
    path = Path(path)
    if not path.is_file():
        return []
    with path.open(newline="") as f:
        rows = [{k: _parse(k, v) for k, v in r.items() if k is not None and v not in ("", None)}
                for r in csv.DictReader(f)]
    if upto_step is not None:
        rows = [r for r in rows if "step" in r and r["step"] <= upto_step]
    return rows


def _parse(column: str, text: str):
    try:
        return int(text)  # counts (iteration, env_steps, episodes) stay integers, so a resumed CSV reads the same
    except ValueError:
        pass
    try:
        x = float(text)
    except ValueError:
        return text
    return int(x) if column == "step" and math.isfinite(x) else x
