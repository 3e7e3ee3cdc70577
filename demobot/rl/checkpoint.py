"""Training checkpoints that survive being killed mid-write, and finding the one to resume from.

A GPU command runs at most 10 minutes, so training is a chain of resumes: every checkpoint is written to
a temporary file in the same folder, fsync'ed and renamed, so the final name only ever holds a complete
file. A checkpoint is one ``torch.save`` of a dict (module/optimizer state dicts, normaliser statistics,
RNG states, the iteration) plus a format marker.
"""
from __future__ import annotations

import glob
import os
import pickle
import re
import tempfile
import time
import warnings
from pathlib import Path

import torch

from demobot.errors import DemoBotError

FORMAT = "demobot-ckpt-1"
_NAME = re.compile(r"^ckpt_(\d+)\.pt$")
_STALE_TMP_S = 600.0  # a temporary file this old is left over from a killed writer, not one in progress


class CheckpointError(DemoBotError):
    """A checkpoint is missing, truncated or not a DemoBot checkpoint."""


def save_checkpoint(path, state: dict, iteration: int | None = None) -> Path:
    """Write ``state`` to ``path`` atomically; adds ``format`` and ``iteration`` (the argument or state's own)."""
    path = Path(path)
    iteration = state.get("iteration") if iteration is None else iteration
    if not isinstance(iteration, int):
        raise TypeError(f"save_checkpoint({path}): iteration must be an int, got {iteration!r}")
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            torch.save({**state, "format": FORMAT, "iteration": iteration}, f)
            f.flush()
            os.fsync(f.fileno())  # the bytes are on disk before the name points at them
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _fsync_dir(path.parent)
    return path


def save_policy_checkpoint(src, dst) -> Path:
    """A checkpoint ``src`` without what only a resume needs (the worlds' states, the success-gated reset's
    stored states, the last observation, RNG states): what ``stage=eval`` loads, a few MB whatever the world
    count (4,096 worlds' reset buffers are ~57 MB, over what a GPU call brings back). Marked
    ``policy_only``; training refuses to resume from it."""
    state = load_checkpoint(src)
    slim = {k: state[k] for k in ("iteration", "env_steps", "ppo", "task", "obs_dim") if k in state}
    slim["env"] = {"curricula": state.get("env", {}).get("curricula", {})}
    slim["policy_only"] = True
    return save_checkpoint(dst, slim)


def _fsync_dir(folder: Path) -> None:
    """Make the rename itself durable (a power loss could otherwise forget it); not possible everywhere."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def load_checkpoint(path, map_location="cpu") -> dict:
    """Load a checkpoint written by :func:`save_checkpoint`; any unreadable file is a one-line CheckpointError."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path}: no such file")
    try:
        # weights_only=False: the state holds numpy arrays, Python RNG states and config objects, which the
        # weights-only unpickler rejects. These files are our own; load only checkpoints you trust.
        state = torch.load(path, map_location=map_location, weights_only=False)
    except (RuntimeError, EOFError, OSError, ValueError, ImportError, AttributeError, pickle.UnpicklingError) as e:
        # a truncated zip is a RuntimeError from PytorchStreamReader, an empty file EOFError, garbage an
        # UnpicklingError; a class that moved since the save is an AttributeError/ImportError
        raise CheckpointError(f"checkpoint {path}: cannot be read, truncated or corrupt ({_first_line(e)})") from None
    if not isinstance(state, dict) or "format" not in state:
        raise CheckpointError(f"checkpoint {path}: not a DemoBot checkpoint (no 'format' marker)")
    if state["format"] != FORMAT:
        raise CheckpointError(f"checkpoint {path}: format '{state['format']}', this DemoBot reads '{FORMAT}'")
    return state


def _first_line(e: BaseException) -> str:
    text = (str(e).strip().splitlines() or [type(e).__name__])[0]
    return text.split(". This is an internal")[0][:160]  # torch's zip errors go on for a paragraph


def checkpoint_iteration(path) -> int | None:
    """The iteration in a ``ckpt_{iteration:06d}.pt`` name, None for any other name."""
    m = _NAME.match(Path(path).name)
    return int(m.group(1)) if m else None


class CheckpointDir:
    """A run's ``checkpoints/`` folder: ``ckpt_{iteration:06d}.pt`` files, the newest ``keep`` kept."""

    def __init__(self, root, keep: int = 3):
        if keep < 1:
            raise ValueError(f"CheckpointDir({root}): keep must be >= 1, got {keep}")
        self.root, self.keep = Path(root), int(keep)

    def path(self, iteration: int) -> Path:
        return self.root / f"ckpt_{iteration:06d}.pt"

    def checkpoints(self) -> list[Path]:
        """Checkpoint files, oldest iteration first (temporary files are not listed)."""
        if not self.root.is_dir():
            return []
        found = [p for p in self.root.iterdir() if checkpoint_iteration(p) is not None]
        return sorted(found, key=checkpoint_iteration)

    def save(self, iteration: int, state: dict) -> Path:
        path = save_checkpoint(self.path(iteration), state, iteration=iteration)
        self._prune()
        return path

    def _prune(self) -> None:
        for old in self.checkpoints()[:-self.keep]:
            old.unlink(missing_ok=True)
        # a writer killed mid-save leaves its temporary file; it is never read, only wastes disk
        now = time.time()
        for tmp in self.root.glob(".ckpt_*.tmp"):
            try:
                if now - tmp.stat().st_mtime > _STALE_TMP_S:
                    tmp.unlink()
            except OSError:
                pass

    def latest_loadable(self, map_location="cpu") -> tuple[Path, dict] | None:
        """The newest checkpoint that loads, and its state; corrupt newer ones are skipped with a warning."""
        for path in reversed(self.checkpoints()):
            try:
                return path, load_checkpoint(path, map_location=map_location)
            except CheckpointError as e:
                warnings.warn(f"skipping unreadable checkpoint: {e}", stacklevel=2)
        return None


def resume_candidates(train_cfg, exclude=None) -> list[Path]:
    """Run folders matching ``train.resume_search`` (globs, relative to the working directory or absolute)."""
    try:
        patterns = list(train_cfg.get("resume_search") or [])
    except Exception:  # noqa: BLE001 - composed outside a Hydra app: no ${hydra:...} to resolve
        patterns = []
    skip = Path(exclude).resolve() if exclude is not None else None
    return sorted({Path(p) for pattern in patterns for p in glob.glob(str(pattern)) if Path(p).resolve() != skip})


def find_resume(resume: str | os.PathLike | None, candidates: list[Path]) -> Path | None:
    """The checkpoint file to resume from.

    ``resume``: None / "" / "none" -> None (fresh start); a ``.pt`` file -> that file; a run directory (or its
    ``checkpoints/`` folder) -> its newest loadable checkpoint; "auto" -> the most recently written loadable
    checkpoint among ``candidates`` (run directories, each with a ``checkpoints/`` folder), None if none.
    """
    if resume is None or str(resume).strip().lower() in ("", "none"):
        return None
    if str(resume).strip().lower() == "auto":
        return _newest_among(candidates)
    path = Path(resume).expanduser()
    if path.is_file():
        return path
    if path.is_dir():
        folder = path / "checkpoints" if (path / "checkpoints").is_dir() else path
        found = CheckpointDir(folder).latest_loadable()
        if found is None:
            raise CheckpointError(f"resume={resume}: no loadable ckpt_*.pt in {folder}")
        return found[0]
    raise CheckpointError(f"resume={resume}: no such checkpoint file or run directory")


def _newest_among(candidates: list[Path]) -> Path | None:
    files = [p for run in candidates for p in CheckpointDir(Path(run) / "checkpoints").checkpoints()]
    # newest written first: "auto" continues the run that was cut off last
    files.sort(key=lambda p: (p.stat().st_mtime, checkpoint_iteration(p)), reverse=True)
    for path in files:
        try:
            load_checkpoint(path)
            return path
        except CheckpointError as e:
            warnings.warn(f"skipping unreadable checkpoint: {e}", stacklevel=3)
    return None
