"""The training loop: rollouts of the residual env, PPO updates, metrics, checkpoints and resume.

One iteration = ``ppo.num_steps_per_env`` control steps of every world (TorchRL's
``step_and_maybe_reset`` resets finished worlds by mask), then one PPO update. A checkpoint holds
everything the next iteration depends on — networks, optimizer, normalizers, the full simulator
state of every world, episode bookkeeping, reset buffers, actuator draws, curricula and every RNG — so
a resumed run logs the same metrics as one that was never interrupted (tested on the CPU backend).
A warm start (``train.warm_start``) continues from a policy-only checkpoint instead: networks, optimizer,
normalizers, curricula and counters, with fresh worlds, for a run moved to another machine (a GPU call
brings back a few MB, not the worlds' reset buffers).
"""
from __future__ import annotations

import logging
import time
from dataclasses import fields
from pathlib import Path

import torch
from tensordict import TensorDict
from tqdm import tqdm

from demobot.components import as_dict
from demobot.errors import ConfigError
from demobot.rl.checkpoint import CheckpointDir, find_resume, load_checkpoint, resume_candidates
from demobot.rl.logger import MetricsLogger, read_metrics
from demobot.rl.ppo import PPO, PPOConfig

log = logging.getLogger("demobot.train")


def ppo_config(cfg) -> PPOConfig:
    raw = as_dict(cfg.get("ppo"))
    known = {f.name for f in fields(PPOConfig)}
    unknown = sorted(set(raw) - known)
    if unknown:
        raise ConfigError(f"ppo: unknown setting(s) {unknown}; known: {sorted(known)}")
    if "seed" in known:
        raw.setdefault("seed", int(cfg.get("seed", 0)))
    if "hidden_dims" in raw:
        raw["hidden_dims"] = tuple(raw["hidden_dims"])
    if raw.get("action_bound") is None:  # the env's residual clip (None under ablation no_clip: no bound)
        raw["action_bound"] = (cfg.get("method") or {}).get("residual_clip")
    if raw.get("obs_clip") is not None and raw["obs_clip"] <= 0:
        raise ConfigError(f"ppo.obs_clip must be positive or null, got {raw['obs_clip']}")
    if raw.get("bound_loss_coef", 0.0) < 0:
        raise ConfigError(f"ppo.bound_loss_coef must be >= 0, got {raw['bound_loss_coef']}")
    return PPOConfig(**raw)


def _rng_state(device) -> dict:
    state = {"torch": torch.get_rng_state()}
    if torch.device(device).type == "cuda":
        state["cuda"] = torch.cuda.get_rng_state(torch.device(device))
    return state


def _set_rng_state(state: dict, device) -> None:
    torch.set_rng_state(state["torch"])
    if "cuda" in state and torch.device(device).type == "cuda":
        torch.cuda.set_rng_state(state["cuda"], torch.device(device))


class Trainer:
    def __init__(self, cfg, env, run_dir: Path):
        self.cfg, self.env, self.run_dir = cfg, env, Path(run_dir)
        self.tcfg = cfg.train
        self.ppo_cfg = ppo_config(cfg)
        torch.manual_seed(int(cfg.seed))  # network initialisation and action sampling
        self.ppo = PPO(env.obs_dim, env.nu, self.ppo_cfg, env.device)
        self.ckpt = CheckpointDir(self.run_dir / "checkpoints", keep=int(self.tcfg.keep_checkpoints))
        self.iteration, self.env_steps = 0, 0
        self.td = None
        rows = self._maybe_resume()
        lcfg = as_dict(cfg.get("logger") or {"name": "csv"})
        backend = lcfg.pop("name", "csv")  # the config group's selector, not wandb's run name
        run_name = f"{env.task.task_name}/{_ablation()}/seed{cfg.seed}"
        self.logger = MetricsLogger(self.run_dir, backend=backend, resume_rows=rows,
                                    wandb={"name": run_name, "config": as_dict(cfg.get("ppo")), **lcfg})

    # --- resume ------------------------------------------------------------------------------------
    def _maybe_resume(self):
        path = find_resume(self.tcfg.get("resume"), resume_candidates(self.tcfg, exclude=self.run_dir))
        warm = self.tcfg.get("warm_start")
        if path is not None and warm:
            raise ConfigError(f"train.resume found {path} and train.warm_start={warm} is set: give one of them")
        if path is None:
            earlier = self.ckpt.checkpoints()
            if earlier:  # session 34: an async warm start in sync's run folder lost its policy to the pruning
                raise ConfigError(f"hydra.run.dir={self.run_dir} holds {earlier[-1].name} of an earlier run: a new run "
                                  f"there would mix its metrics with it and keep_checkpoints (by iteration) could "
                                  f"delete the new run's own; continue it with train.resume={self.run_dir} or give "
                                  f"another hydra.run.dir")
            if warm:  # before the first reset, so its observations see the loaded curricula
                self._warm_start(warm)
            self.td = self.env.reset()
            return None
        state = load_checkpoint(path, map_location="cpu")
        self.load_state(state)
        run = Path(path).parent.parent
        log.info("resuming from %s (iteration %d)", path, self.iteration)
        return read_metrics(run / "metrics.csv", upto_step=self.iteration) if (run / "metrics.csv").exists() else []

    def state(self) -> dict:
        return {"iteration": self.iteration, "env_steps": self.env_steps, "ppo": self.ppo.state_dict(),
                "env": self.env.state_dict(), "td": self.td.cpu().to_dict(), "rng": _rng_state(self.env.device),
                "task": self.env.task.task_name, "obs_dim": self.env.obs_dim}

    def _load_learner(self, state: dict, source) -> None:
        """What a resume and a warm start both take from a checkpoint: the counters and PPO's state, once
        the checkpoint is known to be of this task and observation size."""
        from demobot.rl.checkpoint import CheckpointError

        if state.get("task") != self.env.task.task_name or state.get("obs_dim") != self.env.obs_dim:
            raise CheckpointError(f"{source}: checkpoint of task '{state.get('task')}' (obs {state.get('obs_dim')}) "
                                  f"does not fit task '{self.env.task.task_name}' (obs {self.env.obs_dim})")
        self.iteration, self.env_steps = int(state["iteration"]), int(state["env_steps"])
        self.ppo.load_state_dict(state["ppo"])

    def _warm_start(self, path) -> None:
        """Continue a run elsewhere from its policy-only checkpoint: what it learnt and where its curricula
        stood, counters included (the metrics go on from its iteration); the worlds start afresh and the
        success-gated reset's buffers refill, so this is not the bit-identical resume of ``load_state``."""
        fresh = list(self.tcfg.get("warm_start_fresh_curricula") or [])
        unknown = sorted(set(fresh) - set(self.env.c.curricula))
        if unknown:
            raise ConfigError(f"train.warm_start_fresh_curricula: {unknown} not among this run's curricula "
                              f"{sorted(self.env.c.curricula)}")
        state = load_checkpoint(path, map_location="cpu")
        self._load_learner(state, path)
        curricula = state.get("env", {}).get("curricula", {})
        for k, cur in self.env.c.curricula.items():
            # a fresh one starts at its configured start: a threshold re-opened where the policy stalled
            # (sync's align at 15 cm with the peg 36-45 cm off, docs/results/sync_align_session28/)
            if k in curricula and k not in fresh:
                cur.load_state_dict(curricula[k])
            # fresh worlds move in lockstep at first: their first ended segments are one cohort, not a rate
            cur.hold(int(self.tcfg.get("warm_start_hold") or 0))
        # what each carried curriculum stands at: a curriculum.<name>.start given with a warm start does not apply
        # to it (session 34's sync call passed goal_threshold.start=0.0155 and trained at the carried 0.82 cm)
        carried = {k: v for name, cur in self.env.c.curricula.items() if name in curricula and name not in fresh
                   for k, v in cur.thresholds().items()}
        log.info("warm start from %s (iteration %d, %d env steps; fresh worlds%s%s)", path, self.iteration,
                 self.env_steps, f"; curricula at their start: {fresh}" if fresh else "",
                 f"; carried thresholds {', '.join(f'{k}={v:.4g}' for k, v in carried.items())} (their "
                 f"curriculum.<name>.start does not apply; name them in train.warm_start_fresh_curricula to restart)"
                 if carried else "")

    def load_state(self, state: dict) -> None:
        from demobot.rl.checkpoint import CheckpointError

        if state.get("policy_only"):
            raise CheckpointError("a policy-only checkpoint (save_policy_checkpoint) has no environment state to "
                                  "resume from; continue it with train.warm_start=<file> (fresh worlds) or "
                                  "evaluate it with stage=eval eval.checkpoint=<file>")
        self._load_learner(state, "train.resume")
        self.env.load_state_dict(state["env"])
        self.td = TensorDict(state["td"], batch_size=self.env.batch_size).to(self.env.device)
        _set_rng_state(state["rng"], self.env.device)

    # --- loop ----------------------------------------------------------------------------------------
    def collect(self) -> TensorDict:
        steps = []
        for _ in range(self.ppo_cfg.num_steps_per_env):
            td = self.ppo.act(self.td)
            out, self.td = self.env.step_and_maybe_reset(td)
            steps.append(out)
        return torch.stack(steps, dim=1)  # [N, T]

    def run(self, iterations: int | None = None) -> list[dict]:
        total = int(iterations if iterations is not None else self.tcfg.iterations)
        every = max(1, int(self.tcfg.checkpoint_every))
        limit = self.tcfg.get("time_limit_s")  # stop cleanly (checkpoint, summary) before a machine's limit
        start = time.perf_counter()
        self.stopped_by_time_limit = False
        bar = tqdm(range(self.iteration, total), initial=self.iteration, total=total, unit="it",
                   desc=f"train {self.env.task.task_name} ({self.env.sim.name}, {self.env.n} worlds)")
        for _ in bar:
            t0 = time.perf_counter()
            batch = self.collect()
            if self.env.device.type == "cuda":
                torch.cuda.synchronize()
            t_collect = time.perf_counter() - t0
            stats = self.ppo.update(batch)
            if self.env.device.type == "cuda":
                torch.cuda.synchronize()
            wall = time.perf_counter() - t0
            ep = self.env.stats.pop()
            for cur in self.env.c.curricula.values():
                cur.update(ep)
            self.iteration += 1
            n = batch.numel()
            self.env_steps += n
            row = {"iteration": self.iteration, "env_steps": self.env_steps, **ep,
                   **{f"ppo/{k}": v for k, v in stats.items()}, **_thresholds(self.env),
                   "fps/env_steps_per_s": n / wall, "fps/collect_steps_per_s": n / t_collect,
                   "fps/physics_steps_per_s": n * self.env.cfg.decimation / t_collect}
            self.logger.log(row, step=self.iteration)
            bar.set_postfix(sps=f"{n / wall:,.0f}", subgoals=f"{ep.get('subgoals_reached', float('nan')):.2f}")
            out_of_time = limit is not None and time.perf_counter() - start > float(limit)
            if self.iteration % every == 0 or self.iteration == total or out_of_time:
                self.ckpt.save(self.iteration, self.state())
            if out_of_time:
                self.stopped_by_time_limit = True
                log.info("train.time_limit_s=%s reached at iteration %d; resume with train.resume", limit,
                         self.iteration)
                break
        self.logger.close()
        return self.logger.rows


def _ablation() -> str:
    try:
        from hydra.core.hydra_config import HydraConfig

        return HydraConfig.get().runtime.choices.get("ablation", "none")
    except Exception:  # noqa: BLE001 - not inside a Hydra app
        return "run"


def _thresholds(env) -> dict:
    return {f"curriculum/{k}": float(v) for k, v in env.thresholds().items()}
