"""Stage ``process``: the demonstration pipeline, cached by the content of its inputs and its configs."""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np

from demobot.components import as_dict, build_task
from demobot.demo.format import DemoError, open_demo
from demobot.hands.registry import HAND_ESTIMATOR
from demobot.objects.registry import OBJECT_ESTIMATOR, POSE_REFINER
from demobot.pipeline.artifact import hash_demo, load_processed, write_processed
from demobot.pipeline.process import process_demo
from demobot.pipeline.report import write_report
from demobot.retarget.registry import ARM_IK, RETARGETER
from demobot.scene.builder import build_scene
from demobot.segment.registry import SEGMENTER
from demobot.utils.io import folder_lock, write_json

KINDS = {"hand_estimator": HAND_ESTIMATOR, "object_estimator": OBJECT_ESTIMATOR, "pose_refiner": POSE_REFINER,
         "retargeter": RETARGETER, "arm_ik": ARM_IK, "segmenter": SEGMENTER}


def _versions() -> dict:
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for p in ("demobot", "mujoco", "pin", "torch", "trimesh", "opencv-python-headless"):
        try:
            out[p] = version(p)
        except PackageNotFoundError:
            out[p] = None
    return out


def run_process(cfg, run_dir: Path) -> dict:
    task = build_task(cfg)
    demo_dir = Path(cfg.process.demo_dir or cfg.demo.dir)
    if not (demo_dir / "demo.json").exists():
        raise DemoError(f"{demo_dir}: no demo here; run `stage=demo` first or set process.demo_dir")
    demo = open_demo(demo_dir)
    if demo.task and demo.task != task.task_name:
        raise DemoError(f"{demo_dir}: a demo of task '{demo.task}', not '{task.task_name}'")
    if not cfg.process.demo_dir and task.demo and demo.meta.get("script_hash"):
        # the synthetic demo's default folder outlives a change of the task's script (objects, grasps,
        # layout): processing it would give a prior for the old task without saying so
        from demobot.stages.demo import script_hash

        if demo.meta["script_hash"] != script_hash(cfg, task)[1]:
            raise DemoError(f"{demo_dir}: generated from another demo script of task '{task.task_name}' than the "
                            f"current config; run `stage=demo` (or `stage=all`) to regenerate it, or set "
                            f"process.demo_dir to process it anyway")
    configs = {k: as_dict(cfg[k]) for k in KINDS}
    settings = {"alignment": as_dict(cfg.alignment), "mano": as_dict(cfg.mano)}
    provenance = {"demo": str(demo_dir.resolve()), "demo_hash": hash_demo(demo), "plugins": configs, **settings,
                  "versions": _versions(), "task": task.task_name}
    key = hashlib.sha256(json.dumps({k: v for k, v in provenance.items() if k != "demo"}, sort_keys=True,
                                    default=str).encode()).hexdigest()[:12]
    out = Path(cfg.process.out_dir) / key
    with folder_lock(out):  # jobs of a sweep started together: one processes, the others wait and reuse it
        cached = (out / "processed.json").exists() and not cfg.process.overwrite
        if not cached:
            plugins = {k: reg.build(configs[k]) for k, reg in KINDS.items()}
            scene = build_scene(task.scene_config(visual=False))
            meta, arrays, report = process_demo(demo, task, scene, plugins, settings["alignment"], settings["mano"])
            meta["provenance"] = provenance
            meta["report"] = report
            write_processed(out, meta, arrays)
            write_report(out, report, demo, arrays, task,
                         joints={k[len('hand_joints_'):]: v for k, v in arrays.items() if k.startswith('hand_joints_')})
        meta, arrays = load_processed(out, task=task.task_name)
    summary = {"stage": "process", "task": task.task_name, "artifact": str(out.resolve()), "cached": cached,
               "num_frames": int(len(arrays["q"])), "segments": [s["label"] for s in meta["segments"]],
               "reachable_frames": float(np.mean(arrays["reachable"])), "report": meta["report"]}
    write_json(run_dir / "summary.json", summary)
    return summary
