"""Stage ``eval``: success rate and sub-goals reached over episodes from randomized initial object poses."""
from __future__ import annotations

import logging
import warnings
from pathlib import Path

import torch

from demobot.components import as_dict
from demobot.stages.train import processed_dir
from demobot.utils.io import write_atomic, write_json

log = logging.getLogger("demobot.eval")


def _policy(cfg, env, run_dir: Path):
    """The deterministic policy to evaluate and where it came from (zero residual = replay of the prior).

    ``eval.checkpoint``: a file, a run folder, or ``auto`` (the newest checkpoint of this task, ablation and
    seed under ``train.resume_search``); null = this run's own checkpoints, or ``auto`` when ``stage=eval``
    runs alone (its fresh run folder has none), which then fails instead of silently replaying the prior.
    """
    from demobot.errors import ConfigError
    from demobot.rl.checkpoint import CheckpointDir, find_resume, load_checkpoint, resume_candidates

    path, state = cfg.eval.get("checkpoint"), None
    if not path and cfg.stage == "eval" and cfg.train.enabled:
        path = "auto"
    if path:
        found = find_resume(path, resume_candidates(cfg.train, exclude=run_dir))
        if found is None:
            raise ConfigError(f"eval.checkpoint={path}: no checkpoint of this task/ablation/seed under "
                              f"train.resume_search; pass eval.checkpoint=<file|run folder>, or ablation=prior_only "
                              f"to evaluate the prior")
        path, state = found, load_checkpoint(found)
    elif cfg.train.enabled:
        found = CheckpointDir(run_dir / "checkpoints").latest_loadable()
        path, state = found if found else (None, None)
    if state is None:
        if cfg.train.enabled:
            warnings.warn(f"eval: no checkpoint in {run_dir}/checkpoints; evaluating the prior (zero residual)")
        return (lambda obs: torch.zeros(obs.shape[0], env.nu, device=obs.device)), "prior replay (zero residual)", None
    from demobot.rl.ppo import PPO
    from demobot.rl.trainer import ppo_config

    ppo = PPO(env.obs_dim, env.nu, ppo_config(cfg), env.device)
    ppo.load_state_dict(state["ppo"])
    return ppo.act_inference, str(path), state


def _set_thresholds(cfg, env, state) -> None:
    """``eval.thresholds``: ``final`` = every curriculum at its end (the task's precision: delta_goal 2 mm,
    delta_reach 1 cm, delta_reach_rot 0.26 rad); ``trained`` = where the checkpoint's curricula had got to
    (the start for the prior)."""
    from demobot.errors import ConfigError

    mode = cfg.eval.get("thresholds", "final")
    if mode == "final":
        for cur in env.c.curricula.values():
            cur.finish()
    elif mode == "trained":
        saved = (state or {}).get("env", {}).get("curricula", {})
        for k, cur in env.c.curricula.items():
            if k in saved:
                cur.load_state_dict(saved[k])
    else:
        raise ConfigError(f"eval.thresholds={mode!r}: expected 'final' or 'trained'")


def run_eval(cfg, run_dir: Path) -> dict:
    from demobot.envs.build import make_env
    from demobot.errors import ConfigError
    from demobot.rl.evaluate import evaluate

    run_dir = Path(run_dir)
    episodes = int(cfg.eval.episodes)
    n = int(cfg.eval.num_envs or episodes)
    reset = {k: v for k, v in as_dict(cfg.reset).items() if k in ("pos_noise", "rot_noise")}
    env = make_env(cfg, min(n, episodes), processed_dir(cfg, run_dir), reset_cfg={"name": "initial", **reset})
    policy, source, state = _policy(cfg, env, run_dir)
    _set_thresholds(cfg, env, state)
    world = int(cfg.eval.get("video_world", 0))
    if not 0 <= world < env.n:
        raise ConfigError(f"eval.video_world={world}: the eval runs worlds 0-{env.n - 1}")
    res = evaluate(env, policy, episodes, record_world=world)
    frames = res.pop("qpos_recorded")
    summary = {"stage": "eval", "task": env.task.task_name, "policy": source, "sim": env.sim.name,
               "thresholds": env.thresholds(), "segments": list(env.prior.labels), **res}
    if cfg.eval.video:
        from demobot.utils.video import RenderUnavailable, render_qpos

        try:
            import numpy as np

            render_qpos(env.sim.model, np.stack(frames), run_dir / "rollout.mp4", fps=round(1 / env.dt),
                        camera=cfg.eval.video_camera)
            summary["video"], summary["video_world"] = str(run_dir / "rollout.mp4"), world
        except RenderUnavailable as e:
            warnings.warn(f"eval: no video ({e})")
            summary["video"] = None
    write_json(run_dir / "eval.json", summary)
    write_atomic(run_dir / "eval.md", _markdown(summary))
    return summary


def _threshold(key: str, value: float) -> str:
    rot = key.split("@", 1)[0].endswith("_rot")  # delta_reach_rot@reach_handle: a curriculum's segments
    return f"{key} {value:.2g} rad" if rot else f"{key} {value * 100:.2g} cm"


def _markdown(s: dict) -> str:
    return (f"# Eval: {s['task']}\n\npolicy: {s['policy']}  \nsim: {s['sim']}  \n"
            f"episodes: {s['episodes']} from randomized initial object poses (s0)  \n"
            f"thresholds: {', '.join(_threshold(k, v) for k, v in sorted(s['thresholds'].items()))}\n\n"
            f"| sub-goals reached (mean ± std) | success rate |\n|---|---|\n"
            f"| {s['subgoals_reached_mean']:.2f} ± {s['subgoals_reached_std']:.2f} / {s['sub_goals']} | "
            f"{100 * s['success_rate']:.0f} % |\n\n{_where_they_stopped(s)}\nper episode: {s['per_episode']['subgoals']}\n"
            + (f"\nvideo: {Path(s['video']).name}\n" if s.get("video") else ""))


def _where_they_stopped(s: dict) -> str:
    """One row per number of sub-goals reached: the segment the episodes stopped in and how they ended there (the
    segment's timeout, or early on a dropped, fallen or knocked-over object), which the mean alone hides: async's
    292 stops at 5 of 11 in 232 of 256 trials, 115 of them early, on the handle knocked over in its reach
    (docs/results/async_cpu_session35/)."""
    ep, labels = s["per_episode"], s.get("segments") or []
    rows = ["| sub-goals reached | stopped in | episodes | on the timeout | early: dropped, fallen or knocked over |",
            "|---|---|---|---|---|"]
    for k in sorted(set(ep["subgoals"])):
        idx = [i for i, v in enumerate(ep["subgoals"]) if v == k]
        where = "(succeeded)" if k >= s["sub_goals"] else (labels[k] if k < len(labels) else f"segment {k}")
        rows.append(f"| {k} | {where} | {len(idx)} | {sum(bool(ep['timeout'][i]) for i in idx)} | "
                    f"{sum(bool(ep['dropped'][i]) for i in idx)} |")
    return "\n".join(rows) + "\n"
