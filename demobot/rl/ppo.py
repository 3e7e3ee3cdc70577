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

CUDA graph (``PPOConfig.cuda_graph``): a minibatch step costs about 10 ms on an H100 whatever its size,
which is host time (TorchRL, tensordict, Adam, the per-step ``kl.item()``). With the flag, the step reads
nothing back to the host, so it can be captured once and replayed; see :meth:`PPO.update`.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModule, TensorDictSequential
from torch import nn
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.objectives import ClipPPOLoss
from torchrl.objectives.value import GAE

from demobot.rl.lr_schedule import adaptive_kl_lr, adaptive_kl_lr_
from demobot.rl.normalizer import EmpiricalNormalizer
from demobot.rl.policy import (
    LOG_PROB_KEY,
    GaussianActorNet,
    actor_mean_module,
    build_actor_critic,
)

log = logging.getLogger(__name__)

# the per-sample fields one minibatch step needs (the rest of the rollout is only for GAE)
_TRAIN_KEYS = ("observation", "action", LOG_PROB_KEY, "loc", "scale", "advantage", "value_target", "state_value")
# what one minibatch step reports, in the order of its stats vector
_STEP_STATS = ("loss_policy", "loss_value", "loss_entropy", "loss_bound", "entropy", "kl", "clip_fraction",
               "value_clip_fraction", "explained_variance")
# real training steps run uncaptured before a capture (PyTorch's recipe: cuBLAS handles, autograd's and Adam's
# lazily built state, the allocator), on a side stream
_WARMUP_STEPS = 3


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
    # the adaptive schedule's bounds (rsl_rl's, fixed there): with a few CPU worlds the KL can sit above
    # 2 x desired_kl at the floor (sessions 16-17: 0.015-0.018 at 128 worlds), where the schedule no longer acts
    min_learning_rate: float = 1e-5
    max_learning_rate: float = 1e-2
    gamma: float = 0.99
    lam: float = 0.95
    clip_param: float = 0.2
    value_loss_coef: float = 0.5
    use_clipped_value_loss: bool = True
    entropy_coef: float = 5e-5
    # a penalty on the policy mean beyond +-action_bound, bound_loss_coef * sum_dims relu(|mean| - bound)^2
    # (rl_games' bounds loss). The env clips the residual at method.residual_clip, so a mean past the clip
    # executes the same action whatever the exploration noise: no learning signal reaches it and it
    # random-walks away (session 20: the sync policy's arm means sat beyond the 0.25-rad clip in 76 % of
    # the steps, median 0.44 rad). 0: off, table 4's PPO
    bound_loss_coef: float = 0.0
    action_bound: float | None = None  # None: no bound; ppo_config fills in method.residual_clip
    max_grad_norm: float = 1.0
    empirical_normalization: bool = True
    # the normalised observation clamped to +-obs_clip before both networks (None: not clamped, table 4's). Why:
    # single_one_step on rigid objects had iterations where the normaliser's update alone moved the rollout's
    # policy by a KL of 0.3-7.7 (~1e-5 elsewhere) and the value's explained variance fell to -46
    # (docs/results/gpu_session41/, single_insert_session42/): a few states far outside the statistics
    obs_clip: float | None = None
    value_normalization: bool = True
    hidden_dims: tuple[int, ...] = (512, 256, 128)
    activation: str = "elu"
    init_noise_std: float = 0.1
    seed: int = 0  # minibatch shuffling only; action sampling draws from torch's global generator
    # minibatch steps with no host synchronisation, captured in a CUDA graph on a GPU (uncaptured on the CPU,
    # where it is the same arithmetic as the default path); falls back to that path if capture fails
    cuda_graph: bool = False
    # Adam's fused kernel: one launch for every parameter instead of a multi-tensor loop (15 % of a graphed
    # update's GPU time at 16,384 worlds in session 11); rounds a little differently, so off by default
    fused_adam: bool = False
    # torch.set_float32_matmul_precision for the process ("high": TF32 matrix products on Ampere and later
    # GPUs, 60 % of a graphed update's GPU time is fp32 GEMMs); None leaves torch's setting ("highest")
    matmul_precision: str | None = None

    def mini_batches(self, samples: int) -> int:
        """How many minibatches an update splits ``samples`` into (``num_mini_batches``, fewer where a
        minibatch would fall below ``min_mini_batch_size``)."""
        return max(1, min(self.num_mini_batches, samples // max(1, self.min_mini_batch_size)))


# The GPU settings the speed benchmarks measure as their "fast" row (ppo_update_profile, train_throughput):
# the minibatch step graphed, Adam fused, TF32 matrix products.
GPU_FAST = {"cuda_graph": True, "fused_adam": True, "matmul_precision": "high"}


def as_overrides(settings: dict, group: str = "ppo") -> list[str]:
    """Hydra overrides for a dict of settings: {"cuda_graph": True} -> ["ppo.cuda_graph=true"]."""
    return [f"{group}.{k}={str(v).lower() if isinstance(v, bool) else v}" for k, v in settings.items()]


def gaussian_kl(loc_old: torch.Tensor, scale_old: torch.Tensor, loc: torch.Tensor, scale: torch.Tensor) -> torch.Tensor:
    """KL(old || new) of diagonal Gaussians, summed over the action dimension: [B, A] x 4 -> [B]."""
    return (torch.log(scale / scale_old) + (scale_old.square() + (loc_old - loc).square()) / (2.0 * scale.square())
            - 0.5).sum(-1)


class _ClipPPOLoss(ClipPPOLoss):
    """TorchRL's ``ClipPPOLoss`` without its two host synchronisations per call (same values), so a step can
    be captured in a CUDA graph and the host need not wait for the GPU.

    - ``_get_entropy`` checks ``entropy.isfinite().all()`` on the host to fall back to a Monte-Carlo
      estimate; the actor's ``IndependentNormal`` has a closed-form entropy, finite for any finite
      positive scale, so it is used as it is.
    - ``loss_critic`` tests ``if self.clip_value:``, a device buffer; a float tests the same on the host.

    (TorchRL switches torch.distributions' argument validation off when it is imported, which would
    otherwise be a host synchronisation for every distribution built and every ``log_prob``.)
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        clip_value = self._buffers.pop("clip_value", None)
        if clip_value is not None:
            self.clip_value = float(clip_value)

    def _get_entropy(self, dist, adv_shape: torch.Size) -> torch.Tensor:
        return dist.entropy().unsqueeze(-1)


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
        learning_rate: the current (adapted) learning rate, a float (on the sync-free path the steps use a
            device copy, read back at the end of each update).
        training_mode: when True, :meth:`act` updates the observation normaliser.
    """

    def __init__(self, obs_dim: int, act_dim: int, cfg: PPOConfig | None = None, device: str | torch.device = "cpu"):
        self.cfg = cfg = cfg if cfg is not None else PPOConfig()
        if cfg.schedule not in ("adaptive", "fixed"):
            raise ValueError(f"schedule must be 'adaptive' or 'fixed', got {cfg.schedule!r}")
        if not 0 < cfg.min_learning_rate <= cfg.max_learning_rate:
            raise ValueError(f"ppo.min_learning_rate ({cfg.min_learning_rate}) must be positive and at most "
                             f"ppo.max_learning_rate ({cfg.max_learning_rate})")
        self.device = torch.device(device)
        self.actor, self.critic, self.obs_normalizer = build_actor_critic(
            obs_dim, act_dim, cfg.hidden_dims, cfg.activation, cfg.init_noise_std, self.device, cfg.obs_clip)
        self.actor_mean = actor_mean_module(self.actor)
        self._actor_net = next(m for m in self.actor.modules() if isinstance(m, GaussianActorNet))
        self.value_normalizer = EmpiricalNormalizer(1).to(self.device)
        self.critic_raw = TensorDictSequential(
            self.critic, TensorDictModule(self.value_normalizer.inverse, ["state_value"], ["state_value"]))
        # GAE's default terminated/done semantics: done cuts the lambda-recursion, only terminated stops the
        # bootstrap, so a time-out (truncated, not terminated) bootstraps from V(("next", "observation")).
        self.gae = GAE(gamma=cfg.gamma, lmbda=cfg.lam, value_network=self.critic_raw, device=self.device)
        self.loss = _ClipPPOLoss(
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
        # the sync-free path: the learning rate a 0-dim device tensor that Adam reads and the adaptive rule
        # writes in place (float64: the float rule's numbers exactly); captured in a CUDA graph on a GPU, where
        # Adam must keep its step counts on the device too (capturable, which torch refuses on the CPU)
        self._sync_free = cfg.cuda_graph
        self._capture = cfg.cuda_graph and self.device.type == "cuda"
        self._fused = bool(cfg.fused_adam) or None  # None: torch's own choice, as a plain Adam() makes
        self._lr = torch.tensor(self.learning_rate, dtype=torch.float64, device=self.device)
        # the adaptive rule's settings, once for both paths (the float rule and its device twin)
        self._kl_rule = {"desired_kl": cfg.desired_kl, "min_lr": cfg.min_learning_rate, "max_lr": cfg.max_learning_rate}
        if cfg.matmul_precision is not None:
            if cfg.matmul_precision not in ("highest", "high", "medium"):  # torch would only warn
                raise ValueError(f"ppo.matmul_precision: {cfg.matmul_precision!r} is not one of highest, high, "
                                 "medium (or null for torch's setting)")
            torch.set_float32_matmul_precision(cfg.matmul_precision)  # process-wide
        self.optimizer = torch.optim.Adam(self.params, lr=self._lr if self._sync_free else self.learning_rate,
                                          capturable=self._capture, fused=self._fused)
        self._batch: TensorDictBase | None = None  # static full-batch buffers the step gathers from ...
        self._idx: torch.Tensor | None = None  # ... by this static index
        self._graph: tuple[torch.cuda.CUDAGraph, torch.Tensor] | None = None  # (graph, its stats output)
        self._warmup_left = _WARMUP_STEPS
        self._warned_uneven = False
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
        """One PPO update on a rollout ``batch`` [N, T]; returns the mean of each statistic over minibatches.

        GAE and value normalisation, then ``num_learning_epochs`` x ``num_mini_batches`` minibatch steps, each:
        the minibatch's KL under the current parameters, the adaptive-KL learning rate from it (rsl_rl's
        order), then loss, backward, gradient clipping and Adam.

        Default path: the learning rate is a float, so each step reads the KL back to the host.
        Sync-free path (``cfg.cuda_graph``): the rate is a device tensor updated with ``torch.where``, the
        minibatch is gathered inside the step from static copies of the batch by a static index, and the
        statistics stay on the device until the end of the update. On a GPU the step is captured in a CUDA
        graph after a few uncaptured (real) steps and replayed for every later step, in later updates too;
        it is re-captured when the batch size changes or after :meth:`load_state_dict`. A batch that does
        not split into equal minibatches takes the default path; a failed capture switches to it for good.
        """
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
        # the batch's largest |normalised observation| (before obs_clip): states far outside the statistics
        z_max = self.obs_normalizer.z_max(flat["observation"])
        n = flat.numel()
        num_mini_batches = cfg.mini_batches(n)
        sync_free = self._sync_free and self._prepare_sync_free(flat, num_mini_batches)
        self._set_lr(self._lr if sync_free else self.learning_rate)
        # every epoch's permutation up front: one host-to-device copy (a synchronisation) instead of one per epoch
        perms = torch.stack([torch.randperm(n, generator=self.generator)
                             for _ in range(cfg.num_learning_epochs)]).to(self.device)

        sums = torch.zeros(len(_STEP_STATS), device=self.device)
        kl_before_update = None
        for perm in perms:
            for idx in perm.tensor_split(num_mini_batches):
                if sync_free and self._sync_free:  # (a failed capture turns the latter off mid-update)
                    self._idx.copy_(idx)
                    step_stats = self._replay_or_capture() if self._capture else self._sync_free_step()
                else:
                    step_stats = self._eager_step(flat[idx])
                sums += step_stats
                if kl_before_update is None:
                    # before any gradient step: how far the normaliser moved the rollout policy by itself
                    kl_before_update = step_stats[_STEP_STATS.index("kl")].clone()
        if sync_free and self._sync_free:
            self.learning_rate = float(self._lr)

        steps = cfg.num_learning_epochs * num_mini_batches
        stats = dict(zip(_STEP_STATS, (sums / steps).tolist()))
        stats.update(
            kl_before_update=float(kl_before_update),
            obs_z_max=float(z_max),
            lr=self.learning_rate,
            value_mean=float(raw_values.mean()),
            return_mean=float(raw_returns.mean()),
            action_std=float(self._actor_net.log_std.detach().exp().mean()),
        )
        if cfg.action_bound is not None:  # the rollout's means the env clipped (see bound_loss_coef)
            stats["beyond_bound"] = float((data["loc"].abs() > cfg.action_bound).float().mean())
        return stats

    def _eager_step(self, mb: TensorDictBase) -> torch.Tensor:
        """One minibatch step with the learning rate a float: the adaptive rule reads the KL on the host."""
        kl = self._kl(mb)
        if self.cfg.schedule == "adaptive":
            # rsl_rl: the step about to be taken is sized by how far the policy already moved
            self.learning_rate = adaptive_kl_lr(self.learning_rate, kl.item(), **self._kl_rule)
            self._set_lr(self.learning_rate)
        return self._optimize(mb, kl)

    def _sync_free_step(self) -> torch.Tensor:
        """The same step on ``self._batch[self._idx]`` with the rate in ``self._lr``: nothing read on the host."""
        mb = self._batch[self._idx]
        kl = self._kl(mb)
        if self.cfg.schedule == "adaptive":
            adaptive_kl_lr_(self._lr, kl, **self._kl_rule)
        return self._optimize(mb, kl)

    def _optimize(self, mb: TensorDictBase, kl: torch.Tensor) -> torch.Tensor:
        """Loss, backward, clipping and Adam on ``mb`` [B]; returns the step's statistics [len(_STEP_STATS)]."""
        cfg = self.cfg
        out = self.loss(mb)
        loss_value = out.get("loss_critic", torch.zeros((), device=self.device))
        loss_bound = self._bound_loss(mb)
        loss = out["loss_objective"] + loss_value + out["loss_entropy"] + loss_bound
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        nn.utils.clip_grad_norm_(self.params, cfg.max_grad_norm)
        self.optimizer.step()
        step_stats = {
            "loss_policy": out["loss_objective"],
            "loss_value": loss_value / cfg.value_loss_coef if cfg.value_loss_coef > 0 else loss_value,
            "loss_entropy": out["loss_entropy"],
            "loss_bound": loss_bound,
            "entropy": out["entropy"],
            "kl": kl,
            "clip_fraction": out["clip_fraction"],
            "value_clip_fraction": out.get("value_clip_fraction", torch.zeros((), device=self.device)),
            "explained_variance": out.get("explained_variance", torch.zeros(1, device=self.device)).mean(),
        }
        return torch.stack([step_stats[k].detach() for k in _STEP_STATS])

    # ------------------------------------------------------------- sync-free path
    def _prepare_sync_free(self, flat: TensorDictBase, num_mini_batches: int) -> bool:
        """Copy ``flat`` [n] into the static buffers (new ones, and no graph, when n changed); False when n
        does not split into equal minibatches (a graph has one minibatch size)."""
        n = flat.numel()
        if n % num_mini_batches:
            if not self._warned_uneven:
                log.warning("PPO: %d samples do not split into %d equal minibatches; this update and any other "
                            "such one take the default (uncaptured) path", n, num_mini_batches)
                self._warned_uneven = True
            return False
        if self._batch is not None and self._batch.batch_size == flat.batch_size:
            self._batch.update_(flat)  # in place: the graph reads these very tensors
        else:
            self._batch = flat.clone()
            self._idx = torch.empty(n // num_mini_batches, dtype=torch.long, device=self.device)
            self._drop_graph()
        self._lr.fill_(self.learning_rate)
        return True

    def _drop_graph(self) -> None:
        self._graph = None
        self._warmup_left = _WARMUP_STEPS

    def _replay_or_capture(self) -> torch.Tensor:
        """One sync-free step on the GPU: a replay of the captured graph, or, before there is one, a warm-up
        step or the capture (each a real step). A failure switches the run to the default path."""
        if self._graph is not None:
            graph, step_stats = self._graph
            graph.replay()
            return step_stats
        lr_before = self._lr.clone()  # a failed warm-up step may have moved it already
        try:
            if self._warmup_left > 0:
                self._warmup_left -= 1
                side = torch.cuda.Stream(self.device)
                side.wait_stream(torch.cuda.current_stream(self.device))
                try:
                    with torch.cuda.stream(side):
                        return self._sync_free_step()
                finally:
                    torch.cuda.current_stream(self.device).wait_stream(side)
            graph = torch.cuda.CUDAGraph()
            self.optimizer.zero_grad(set_to_none=True)  # backward allocates the gradients in the graph's pool
            with torch.cuda.graph(graph):
                step_stats = self._sync_free_step()
        except Exception as e:  # whatever the cause, the default path still trains
            log.warning("PPO: CUDA graph capture failed (%s: %s); the update runs uncaptured on the default "
                        "path for the rest of the run", type(e).__name__, e)
            self._lr.copy_(lr_before)
            self.learning_rate = float(self._lr)
            self._sync_free = self._capture = False
            self._drop_graph()
            self._configure_optimizer()
            return self._eager_step(self._batch[self._idx])
        self._graph = graph, step_stats
        graph.replay()  # capturing recorded the step without running it
        return step_stats

    def _set_lr(self, lr) -> None:
        """Every parameter group's rate: a float (eager path) or the device tensor (sync-free path)."""
        for group in self.optimizer.param_groups:
            group["lr"] = lr

    def _configure_optimizer(self) -> None:
        """Give Adam this path's learning rate (float or device tensor) and step-count placement (host, or the
        device when capturable), whatever the optimiser state it was loaded from."""
        self._set_lr(self._lr if self._sync_free else self.learning_rate)
        for group in self.optimizer.param_groups:
            group["capturable"] = self._capture
            group["fused"] = self._fused  # a checkpoint's groups carry its run's choice
        for state in self.optimizer.state.values():
            if "step" in state:
                state["step"] = state["step"].to(self.device if self._capture else "cpu")

    def _bound_loss(self, mb: TensorDictBase) -> torch.Tensor:
        """bound_loss_coef * mean over ``mb`` of sum_dims relu(|mean action| - action_bound)^2 (0 when off)."""
        cfg = self.cfg
        if cfg.bound_loss_coef <= 0 or cfg.action_bound is None:
            return torch.zeros((), device=self.device)
        loc, _ = self._actor_net(mb["observation"])
        return cfg.bound_loss_coef * (loc.abs() - cfg.action_bound).clamp(min=0).square().sum(-1).mean()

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
            "optimizer": self._portable_optimizer_state(),
            "learning_rate": self.learning_rate,
            "generator": self.generator.get_state(),
        }

    def load_state_dict(self, sd: dict) -> None:
        self.actor.load_state_dict(sd["actor"])
        self.critic.load_state_dict(sd["critic"])
        self.obs_normalizer.load_state_dict(sd["obs_normalizer"])
        self.value_normalizer.load_state_dict(sd["value_normalizer"])
        self.optimizer.load_state_dict(sd["optimizer"])  # new state tensors: a captured graph reads the old ones
        self.learning_rate = float(sd["learning_rate"])
        self._lr.fill_(self.learning_rate)
        self._configure_optimizer()
        self._drop_graph()
        self.generator.set_state(sd["generator"].cpu())

    def _portable_optimizer_state(self) -> dict:
        """Adam's state as the default path's (non-capturable, float learning rate) Adam saves it, so a
        checkpoint loads on either path and in code from before the sync-free one."""
        sd = self.optimizer.state_dict()  # (its state dicts are the live ones: copy, do not edit)
        return {"state": {k: {**v, "step": v["step"].cpu()} if "step" in v else dict(v)
                          for k, v in sd["state"].items()},
                "param_groups": [{**g, "lr": self.learning_rate, "capturable": False, "fused": None}
                                 for g in sd["param_groups"]]}
