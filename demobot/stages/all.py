"""Stage ``all``: demo -> process -> train -> eval, one summary."""
from demobot.stages.demo import run_demo
from demobot.stages.eval import run_eval
from demobot.stages.process import run_process
from demobot.stages.train import run_train
from demobot.utils.io import write_json


def run_all(cfg, run_dir):
    demo = run_demo(cfg, run_dir)
    processed = run_process(cfg, run_dir)
    train = run_train(cfg, run_dir)
    evaluation = run_eval(cfg, run_dir)
    summary = {"stage": "all", "demo": demo, "process": processed, "train": train, "eval": evaluation}
    write_json(run_dir / "summary.json", summary)  # replaces the per-stage summaries
    return summary
