"""PPO with an adaptive-KL learning rate, built from TorchRL parts (rsl_rl's ``PPO`` is the model).

One iteration, with N worlds and T = ``num_steps_per_env`` steps:

    rollout : td = ppo.act(td) for T steps -> batch [N, T] (time last) with
              "observation" [N, T, O], "action" [N, T, A], LOG_PROB_KEY [N, T], "loc"/"scale" [N, T, A],
              ("next", "observation") [N, T, O], ("next", "reward"|"done"|"terminated"|"truncated") [N, T, 1]
    update  : GAE -> value targets -> num_learning_epochs x num_mini_batches steps of ClipPPOLoss

Value normalisation: the critic network predicts values in the units of ``value_normalizer`` (an
``EmpiricalNormalizer(1)`` over the value targets). GAE runs on the denormalised values (``critic_raw``),
and the value loss compares the network output with the normalised targets, so the loss scale stays
near one whatever the reward scale.
"""
from __future__ import annotations

from dataclasses import dataclass

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModule, TensorDictSequential
from torch import nn
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.objectives import ClipPPOLoss
from torchrl.objectives.value import GAE

from demobot.rl.lr_schedule import adaptive_kl_lr
from demobot.rl.normalizer import EmpiricalNormalizer
from demobot.rl.policy import (
    LOG_PROB_KEY,
    GaussianActorNet,
    actor_mean_module,
    build_actor_critic,
)

# the per-sample fields one minibatch step needs (the rest of the rollout is only for GAE)
_TRAIN_KEYS = ("observation", "action", LOG_PROB_KEY, "loc", "scale", "advantage", "value_target", "state_value")


@dataclass
class PPOConfig:
    """The report's table 4 (rsl_rl names); the network sizes are rsl_rl's defaults."""

    num_steps_per_env: int = 24
    num_learning_epochs: int = 4
    num_mini_batches: int = 32
    # a floor on the minibatch size: with a few CPU worlds, 32 minibatches of 6 samples are noise (and slow);
    # at the report's scale (thousands of worlds) it never binds
    min_mini_batch_size: int = 256
    learning_rate: float = 5e-4
    schedule: str = "adaptive"  # "adaptive" (KL-driven) or "fixed"
    desired_kl: float = 0.008
    gamma: float = 0.99
    lam: float = 0.95
    clip_param: float = 0.2
    value_loss_coef: float = 0.5
    use_clipped_value_loss: bool = True
    entropy_coef: float = 5e-5
    max_grad_norm: float = 1.0
    empirical_normalization: bool = True
    value_normalization: bool = True
    hidden_dims: tuple[int, ...] = (512, 256, 128)
    activation: str = "elu"
    init_noise_std: float = 0.1
    seed: int = 0  # minibatch shuffling only; action sampling draws from torch's global generator

    def mini_batches(self, samples: int) -> int:
        """How many minibatches an update splits ``samples`` into (``num_mini_batches``, fewer where a
        minibatch would fall below ``min_mini_batch_size``)."""
        return max(1, min(self.num_mini_batches, samples // max(1, self.min_mini_batch_size)))


def gaussian_kl(loc_old: torch.Tensor, scale_old: torch.Tensor, loc: torch.Tensor, scale: torch.Tensor) -> torch.Tensor:
    """KL(old || new) of diagonal Gaussians, summed over the action dimension: [B, A] x 4 -> [B]."""
    return (torch.log(scale / scale_old) + (scale_old.square() + (loc_old - loc).square()) / (2.0 * scale.square())
            - 0.5).sum(-1)


class PPO:
    """Clipped PPO (TorchRL ``ClipPPOLoss`` + ``GAE``) with rsl_rl's schedule, normalisers and minibatching.

    Args:
        obs_dim: O, the observation size.
        act_dim: A, the action (residual) size.
        cfg: hyperparameters.
        device: where the networks, normalisers and batches live.

    Attributes:
        actor, critic: the TorchRL modules (see :func:`build_actor_critic`).
        obs_normalizer, value_normalizer: the running normalisers.
        critic_raw: the critic in reward units (critic -> ``value_normalizer.inverse``), what GAE evaluates.
        learning_rate: the current (adapted) learning rate.
        training_mode: when True, :meth:`act` updates the observation normaliser.
    """

    def __init__(self, obs_dim: int, act_dim: int, cfg: PPOConfig | None = None, device: str | torch.device = "cpu"):
        self.cfg = cfg = cfg if cfg is not None else PPOConfig()
        if cfg.schedule not in ("adaptive", "fixed"):
            raise ValueError(f"schedule must be 'adaptive' or 'fixed', got {cfg.schedule!r}")
        self.device = torch.device(device)
        self.actor, self.critic, self.obs_normalizer = build_actor_critic(
            obs_dim, act_dim, cfg.hidden_dims, cfg.activation, cfg.init_noise_std, self.device)
        self.actor_mean = actor_mean_module(self.actor)
        self._actor_net = next(m for m in self.actor.modules() if isinstance(m, GaussianActorNet))
        self.value_normalizer = EmpiricalNormalizer(1).to(self.device)
        self.critic_raw = TensorDictSequential(
            self.critic, TensorDictModule(self.value_normalizer.inverse, ["state_value"], ["state_value"]))
        # GAE's default terminated/done semantics: done cuts the lambda-recursion, only terminated stops the
        # bootstrap, so a time-out (truncated, not terminated) bootstraps from V(("next", "observation")).
        self.gae = GAE(gamma=cfg.gamma, lmbda=cfg.lam, value_network=self.critic_raw, device=self.device)
        self.loss = ClipPPOLoss(
            self.actor, self.critic,
            clip_epsilon=cfg.clip_param,
            entropy_coeff=cfg.entropy_coef,
            critic_coeff=cfg.value_loss_coef,
            loss_critic_type="l2",
            normalize_advantage=True,
            clip_value=cfg.clip_param if cfg.use_clipped_value_loss else None,
            # plain modules: the optimiser steps the very parameters the actor uses in rollouts
            functional=False,
        )
        self.params = list({id(p): p for p in [*self.actor.parameters(), *self.critic.parameters()]}.values())
        self.learning_rate = float(cfg.learning_rate)
        self.optimizer = torch.optim.Adam(self.params, lr=self.learning_rate)
        self.generator = torch.Generator().manual_seed(cfg.seed)
        self.training_mode = True

    # ------------------------------------------------------------------ acting
    def train_mode(self) -> None:
        self.training_mode = True

    def eval_mode(self) -> None:
        self.training_mode = False

    @torch.no_grad()
    def act(self, td: TensorDictBase) -> TensorDictBase:
        """Sample an action: ``td`` [N] with "observation" [N, O] gains "loc", "scale", "action" [N, A], LOG_PROB_KEY [N]."""
        if self.training_mode and self.cfg.empirical_normalization:
            self.obs_normalizer.update(td["observation"])
        with set_exploration_type(ExplorationType.RANDOM):
            return self.actor(td)

    @torch.no_grad()
    def act_inference(self, obs: torch.Tensor) -> torch.Tensor:
        """Deterministic policy: ``obs`` [N, O] -> mean action [N, A]."""
        return self.actor_mean(obs)

    # ---------------------------------------------------------------- learning
    @torch.no_grad()
    def compute_returns(self, batch: TensorDictBase) -> TensorDictBase:
        """GAE on a rollout ``batch`` [N, T] -> a new tensordict (same tensors) with, in reward units,
        "state_value" V(s_t), "advantage" A_t and "value_target" A_t + V(s_t), each [N, T, 1]."""
        # stale values from the rollout would be reused silently (GAE skips a present value key)
        batch = batch.exclude("state_value", "advantage", "value_target", ("next", "state_value"))
        return self.gae(batch)

    def update(self, batch: TensorDictBase) -> dict[str, float]:
        """One PPO update on a rollout ``batch`` [N, T]; returns the mean of each statistic over minibatches."""
        cfg = self.cfg
        data = self.compute_returns(batch)
        with torch.no_grad():
            # the network's own outputs (normalised with the statistics it was evaluated under) are the
            # old values value-clipping measures against; the targets use the updated statistics
            raw_values, raw_returns = data["state_value"], data["value_target"]
            data["state_value"] = self.value_normalizer(raw_values)
            if cfg.value_normalization:
                self.value_normalizer.update(raw_returns.reshape(-1, 1))
            data["value_target"] = self.value_normalizer(raw_returns)
        flat = data.select(*_TRAIN_KEYS).reshape(-1)
        n = flat.numel()
        num_mini_batches = cfg.mini_batches(n)

        sums: dict[str, torch.Tensor] = {}
        steps = 0
        kl_before_update = None
        for _ in range(cfg.num_learning_epochs):
            perm = torch.randperm(n, generator=self.generator).to(self.device)
            for idx in perm.tensor_split(num_mini_batches):
                mb = flat[idx]
                kl = self._kl(mb)
                if kl_before_update is None:
                    # before any gradient step: how far the normaliser moved the rollout policy by itself
                    kl_before_update = float(kl)
                if cfg.schedule == "adaptive":
                    # rsl_rl: the step about to be taken is sized by how far the policy already moved
                    self.learning_rate = adaptive_kl_lr(self.learning_rate, kl.item(), cfg.desired_kl)
                    for group in self.optimizer.param_groups:
                        group["lr"] = self.learning_rate
                out = self.loss(mb)
                loss_value = out.get("loss_critic", torch.zeros((), device=self.device))
                loss = out["loss_objective"] + loss_value + out["loss_entropy"]
                self.optimizer.zero_grad(set_to_none=True)
                loss.backward()
                nn.utils.clip_grad_norm_(self.params, cfg.max_grad_norm)
                self.optimizer.step()

                step_stats = {
                    "loss_policy": out["loss_objective"],
                    "loss_value": loss_value / cfg.value_loss_coef if cfg.value_loss_coef > 0 else loss_value,
                    "loss_entropy": out["loss_entropy"],
                    "entropy": out["entropy"],
                    "kl": kl,
                    "clip_fraction": out["clip_fraction"],
                    "value_clip_fraction": out.get("value_clip_fraction", torch.zeros((), device=self.device)),
                    "explained_variance": out.get("explained_variance", torch.zeros(1, device=self.device)).mean(),
                }
                for k, v in step_stats.items():
                    sums[k] = sums.get(k, 0.0) + v.detach()
                steps += 1

        stats = {k: float(v / steps) for k, v in sums.items()}
        stats.update(
            kl_before_update=kl_before_update,
            lr=self.learning_rate,
            value_mean=float(raw_values.mean()),
            return_mean=float(raw_returns.mean()),
            action_std=float(self._actor_net.log_std.detach().exp().mean()),
        )
        return stats

    @torch.no_grad()
    def _kl(self, mb: TensorDictBase) -> torch.Tensor:
        """Mean KL between the rollout policy (stored "loc"/"scale") and the current one on ``mb`` [B]: []."""
        loc, scale = self._actor_net(mb["observation"])
        return gaussian_kl(mb["loc"], mb["scale"], loc, scale).mean()

    # ------------------------------------------------------------- checkpoints
    def state_dict(self) -> dict:
        """Everything a resumed run needs to continue bit-identically (given torch's global RNG state)."""
        return {
            "actor": self.actor.state_dict(),
            "critic": self.critic.state_dict(),
            "obs_normalizer": self.obs_normalizer.state_dict(),
            "value_normalizer": self.value_normalizer.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "learning_rate": self.learning_rate,
            "generator": self.generator.get_state(),
        }

    def load_state_dict(self, sd: dict) -> None:
        self.actor.load_state_dict(sd["actor"])
        self.critic.load_state_dict(sd["critic"])
        self.obs_normalizer.load_state_dict(sd["obs_normalizer"])
        self.value_normalizer.load_state_dict(sd["value_normalizer"])
        self.optimizer.load_state_dict(sd["optimizer"])
        self.learning_rate = float(sd["learning_rate"])
        for group in self.optimizer.param_groups:
            group["lr"] = self.learning_rate
        self.generator.set_state(sd["generator"].cpu())
