"""Stages of a run, chosen by ``stage=``. Each takes the resolved config and the run folder.

Stages are imported when they run, so a machine that only trains (the GPU machine) does not need what
the demonstration pipeline imports (OpenCV, scipy, trimesh, pinocchio).
"""
import importlib

STAGES = {
    "scene": "demobot.stages.scene_check:run_scene_check",
    "demo": "demobot.stages.demo:run_demo",
    "process": "demobot.stages.process:run_process",
    "train": "demobot.stages.train:run_train",
    "eval": "demobot.stages.eval:run_eval",
    "all": "demobot.stages.all:run_all",
}


def get_stage(name: str):
    module, fn = STAGES[name].split(":")
    return getattr(importlib.import_module(module), fn)
