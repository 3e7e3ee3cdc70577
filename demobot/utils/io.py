"""Atomic writes (a reader never sees a half-written file that looks complete) and folder locks."""
from __future__ import annotations

import fcntl
import json
import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path


def write_atomic(path, data: bytes | str) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_json(path, obj) -> None:
    write_atomic(path, json.dumps(obj, indent=2, sort_keys=True, default=float) + "\n")


@contextmanager
def atomic_dir(path):
    """Build a folder in a temporary sibling; it replaces ``path`` only when the block finishes."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}."))
    try:
        yield tmp
        if path.exists():
            shutil.rmtree(path)
        tmp.rename(path)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


FAILED = "FAILED"  # a sweep job that raised leaves this file (the error) in its folder; demobot.report lists it


@contextmanager
def folder_lock(folder):
    """Hold an exclusive lock on ``<folder>.lock`` while a cached folder is checked and (re)built.

    The jobs of a sweep share one demo and one processed artifact per task; started together, each would
    see no cache, build it, and replace the folder while another reads it. With the lock the first builds
    and the others wait, then find the cache. flock is released when the process dies, so a killed job
    leaves no stale lock (the empty .lock file stays; it is harmless).
    """
    lock = Path(f"{Path(folder)}.lock")
    lock.parent.mkdir(parents=True, exist_ok=True)
    with lock.open("a") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)
