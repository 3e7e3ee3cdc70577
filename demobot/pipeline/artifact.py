"""The processed-demo artifact: one versioned folder the RL stage loads.

    processed.json  {"format": "demobot-processed-1", "task", "joint_names" (actuator order), "segments":
                     [{"label", "stage", "start", "end"}], "provenance": {inputs' hashes, plug-ins and their
                     configs, package versions, hand layer}, "fps"}
    processed.npz   q [T,nu] full-body joint targets, object_<name> [T,4,4] world poses,
                    goal_<i>_<name> [K,3] sub-goal keypoints of segment i, reachable [T] (IK converged)

Written atomically (a temporary folder renamed at the end); :func:`load_processed` checks the format,
the task and the joint names against what the caller expects.
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np

from demobot.errors import DemoBotError
from demobot.utils.io import atomic_dir

FORMAT = "demobot-processed-1"


class ArtifactError(DemoBotError):
    pass


def hash_demo(demo) -> str:
    """Content hash of a demo folder: demo.json, every frame, meshes and ground truth."""
    h = hashlib.sha256()
    for p in sorted(Path(demo.root).rglob("*")):
        if p.is_file():
            h.update(str(p.relative_to(demo.root)).encode())
            h.update(p.read_bytes())
    return h.hexdigest()[:16]


def write_processed(root, meta: dict, arrays: dict) -> Path:
    with atomic_dir(root) as tmp:
        np.savez_compressed(tmp / "processed.npz", **arrays)
        (tmp / "processed.json").write_text(json.dumps({"format": FORMAT, **meta}, indent=2, default=float))
    return Path(root)


def load_processed(root, task: str | None = None, joint_names: list | None = None) -> tuple[dict, dict]:
    root = Path(root)
    meta_path = root / "processed.json"
    try:
        meta = json.loads(meta_path.read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise ArtifactError(f"{meta_path}: not a processed demo ({e})") from None
    if meta.get("format") != FORMAT:
        raise ArtifactError(f"{meta_path}: format {meta.get('format')!r}, this DemoBot reads {FORMAT!r}")
    if task is not None and meta.get("task") != task:
        raise ArtifactError(f"{meta_path}: processed for task '{meta.get('task')}', not '{task}'")
    if joint_names is not None and meta.get("joint_names") != list(joint_names):
        raise ArtifactError(f"{meta_path}: joint names differ from the scene's (another robot or version?)")
    with np.load(root / "processed.npz") as z:
        arrays = {k: z[k] for k in z.files}
    return meta, arrays
