"""Stages of a run, chosen by ``stage=``. Each takes the resolved config and the run folder."""
from demobot.stages.demo import run_demo
from demobot.stages.scene_check import run_scene_check

STAGES = {"scene": run_scene_check, "demo": run_demo}
