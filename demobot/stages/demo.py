"""Stage ``demo``: the task's synthetic demonstration, written once and reused while its script is unchanged."""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

from demobot.components import as_dict, build_task
from demobot.demo.format import DemoError, open_demo
from demobot.demo.synthetic.generate import generate_demo
from demobot.errors import ConfigError
from demobot.utils.io import folder_lock, write_json

# Bumped when the generator's output changes for the same script (2: reach keyframes at the grasp), so
# demo folders cached by an older generator are regenerated instead of reused.
GENERATOR_VERSION = 2


def _script_hash(task, demo_cfg: dict) -> str:
    payload = {"generator": GENERATOR_VERSION, "demo": demo_cfg, "objects": [o.__dict__ for o in task.objects],
               "segments": [s.__dict__ for s in task.segments], "table_height": task.table_height}
    return hashlib.sha256(json.dumps(payload, sort_keys=True, default=str).encode()).hexdigest()[:16]


def script_hash(cfg, task) -> tuple[dict, str]:
    """The task's demo script (its ``demo`` section with ``demo.script_overrides``) and its hash."""
    demo_cfg = {**task.demo, **as_dict(cfg.demo.get("script_overrides") or {})}
    return demo_cfg, _script_hash(task, demo_cfg)


def run_demo(cfg, run_dir: Path) -> dict:
    task = build_task(cfg)
    if not task.demo:
        raise ConfigError(f"task '{task.task_name}' has no 'demo' section: nothing to generate")
    out = Path(cfg.demo.dir)
    demo_cfg, h = script_hash(cfg, task)
    with folder_lock(out):  # the cache check must see what a concurrent job is writing: inside the lock
        cached = False
        if out.exists() and not cfg.demo.overwrite:
            try:
                cached = open_demo(out).meta.get("script_hash") == h
            except DemoError:
                cached = False
        if not cached:
            generate_demo(task, out, demo_cfg, progress=True, extra={"script_hash": h})
        demo = open_demo(out)
    summary = {"stage": "demo", "task": task.task_name, "demo_dir": str(out.resolve()), "cached": cached,
               "num_frames": demo.num_frames, "fps": demo.fps,
               "keyframes": [[k.frame, k.label] for k in demo.keyframes], "source": demo.source}
    write_json(run_dir / "summary.json", summary)
    return summary
