"""Stages of a run, chosen by ``stage=``. Each takes the resolved config and the run folder."""
from demobot.stages.demo import run_demo
from demobot.stages.process import run_process
from demobot.stages.scene_check import run_scene_check
from demobot.utils.io import write_json


def run_all(cfg, run_dir):
    """demo -> process (train and eval join when the RL stage exists)."""
    demo = run_demo(cfg, run_dir)
    processed = run_process(cfg, run_dir)
    summary = {"stage": "all", "demo": demo, "process": processed}
    write_json(run_dir / "summary.json", summary)  # replaces the per-stage summaries
    return summary


STAGES = {"scene": run_scene_check, "demo": run_demo, "process": run_process, "all": run_all}
