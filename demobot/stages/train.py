"""Stage ``train``: residual PPO on the task's processed demo (report sec. 3.2), checkpointed and resumable."""
from __future__ import annotations

import logging
from pathlib import Path

from demobot.components import as_dict
from demobot.utils.io import write_json

log = logging.getLogger("demobot.train")


def processed_dir(cfg, run_dir: Path) -> Path:
    """``train.processed``, or the artifact of stages demo -> process (both cached, so cheap when done)."""
    if cfg.train.get("processed"):
        return Path(cfg.train.processed)
    from demobot.stages.demo import run_demo
    from demobot.stages.process import run_process

    if not cfg.process.get("demo_dir"):
        run_demo(cfg, run_dir)
    return Path(run_process(cfg, run_dir)["artifact"])


def export_meta(env, cfg) -> dict:
    return {"task": env.task.task_name, "obs_layout": env.obs_layout, "joint_names": env.joint_names,
            "residual_clip": env.cfg.residual_clip, "motion_prior": env.cfg.motion_prior,
            "control_dt": env.dt, "decimation": env.cfg.decimation, "segments": env.prior.labels,
            "action": "residual Delta_a [nu] added to the demo's joint targets a_demo (rad)",
            "actuator": as_dict(cfg.actuator)}


def run_train(cfg, run_dir: Path) -> dict:
    run_dir = Path(run_dir)
    if not cfg.train.enabled:
        summary = {"stage": "train", "skipped": "train.enabled=false (ablation prior_only: eval replays the prior)"}
        write_json(run_dir / "train_summary.json", summary)
        return summary
    from demobot.envs.build import make_env
    from demobot.rl.trainer import Trainer

    art = processed_dir(cfg, run_dir)
    env = make_env(cfg, int(cfg.train.num_envs), art)
    trainer = Trainer(cfg, env, run_dir)
    rows = trainer.run()
    last = rows[-1] if rows else {}
    ended = [r["subgoals_reached"] for r in rows if r.get("subgoals_reached") == r.get("subgoals_reached")
             and r.get("subgoals_reached") is not None]  # NaN: no episode ended in that iteration
    summary = {"stage": "train", "task": env.task.task_name, "sim": env.sim.name, "device": str(env.device),
               "num_envs": env.n, "iterations": trainer.iteration, "env_steps": trainer.env_steps,
               "processed": str(art.resolve()), "metrics": str(run_dir / "metrics.csv"),
               "checkpoint": str(trainer.ckpt.checkpoints()[-1]) if trainer.ckpt.checkpoints() else None,
               "final": {k: last.get(k) for k in ("subgoals_reached", "success_rate", "fps/env_steps_per_s")},
               # the sweepers' objective: mean sub-goals reached over the last 10 iterations that ended episodes
               "objective": float(sum(ended[-10:]) / len(ended[-10:])) if ended else 0.0}
    if trainer.stopped_by_time_limit:  # a time-boxed sweep: fewer iterations than a faster job is not behind
        summary["stopped"] = f"train.time_limit_s={cfg.train.time_limit_s}"
    if cfg.train.get("export", True):
        from demobot.rl.export import export_policy
        from demobot.rl.policy import actor_mean_module

        summary["export"] = export_policy(actor_mean_module(trainer.ppo.actor), env.obs_dim, run_dir / "policy",
                                          export_meta(env, cfg))
    write_json(run_dir / "train_summary.json", summary)
    return summary
