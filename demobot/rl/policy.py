"""Gaussian actor and critic as TorchRL modules, sharing one observation normaliser.

    actor : "observation" [B, O] -> normaliser -> MLP -> "loc" [B, A];  "scale" = exp(log_std) [B, A]
            -> IndependentNormal -> "action" [B, A], LOG_PROB_KEY [B]
    critic: "observation" [B, O] -> normaliser -> MLP -> "state_value" [B, 1]

The actor MLP's last layer starts at zero weights and biases, so a fresh policy's mean residual is
exactly zero and the robot first replays the demonstration (report sec. 3, "learn-then-optimize").
"""
from __future__ import annotations

from collections.abc import Sequence

import torch
from tensordict.nn import InteractionType, TensorDictModule
from torch import nn
from torchrl.modules import IndependentNormal, ProbabilisticActor, ValueOperator

from demobot.rl.normalizer import EmpiricalNormalizer

# The key torchrl 0.15 / tensordict 0.15 write the sample's log-probability to (``<action key>_log_prob``).
LOG_PROB_KEY = "action_log_prob"

ACTIVATIONS = {"elu": nn.ELU, "relu": nn.ReLU, "tanh": nn.Tanh, "selu": nn.SELU, "gelu": nn.GELU,
               "silu": nn.SiLU, "lrelu": nn.LeakyReLU}


def mlp(in_dim: int, out_dim: int, hidden: Sequence[int], activation: str) -> nn.Sequential:
    """``[B, in_dim] -> [B, out_dim]``: Linear + activation per hidden size, then a plain Linear."""
    if activation not in ACTIVATIONS:
        raise KeyError(f"unknown activation {activation!r}; available: {sorted(ACTIVATIONS)}")
    layers, d = [], in_dim
    for h in hidden:
        layers += [nn.Linear(d, h), ACTIVATIONS[activation]()]
        d = h
    layers.append(nn.Linear(d, out_dim))
    return nn.Sequential(*layers)


class GaussianActorNet(nn.Module):
    """Raw observation [B, O] -> (loc [B, A], scale [B, A]); scale is state-independent."""

    def __init__(self, normalizer: EmpiricalNormalizer, net: nn.Sequential, act_dim: int, init_noise_std: float):
        super().__init__()
        self.normalizer = normalizer
        self.net = net
        # log-parameterised so the std stays positive whatever the optimiser does
        self.log_std = nn.Parameter(torch.full((act_dim,), float(init_noise_std)).log())

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        loc = self.net(self.normalizer(obs))
        return loc, self.log_std.exp().expand_as(loc)


class ValueNet(nn.Module):
    """Raw observation [B, O] -> value [B, 1] (in the value normaliser's units when PPO normalises values)."""

    def __init__(self, normalizer: EmpiricalNormalizer, net: nn.Sequential):
        super().__init__()
        self.normalizer = normalizer
        self.net = net

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.net(self.normalizer(obs))


def build_actor_critic(obs_dim: int, act_dim: int, hidden: Sequence[int] = (512, 256, 128), activation: str = "elu",
                       init_noise_std: float = 0.1, device: str | torch.device = "cpu", obs_clip: float | None = None
                       ) -> tuple[ProbabilisticActor, ValueOperator, EmpiricalNormalizer]:
    """Build ``(actor, critic, obs_normalizer)``; both networks read "observation" through ``obs_normalizer``.

    ``actor(td)`` writes "loc", "scale", "action" and :data:`LOG_PROB_KEY`; it samples unless an
    exploration type says otherwise (``tensordict.nn.set_interaction_type``). ``critic(td)`` writes "state_value".
    ``obs_clip``: the normalised observation both read is clamped to +-obs_clip (None: not clamped).
    """
    obs_normalizer = EmpiricalNormalizer(obs_dim, clip=obs_clip)
    actor_mlp = mlp(obs_dim, act_dim, hidden, activation)
    nn.init.zeros_(actor_mlp[-1].weight)
    nn.init.zeros_(actor_mlp[-1].bias)
    actor_net = GaussianActorNet(obs_normalizer, actor_mlp, act_dim, init_noise_std)
    actor = ProbabilisticActor(
        TensorDictModule(actor_net, in_keys=["observation"], out_keys=["loc", "scale"]),
        in_keys=["loc", "scale"],
        out_keys=["action"],
        distribution_class=IndependentNormal,
        return_log_prob=True,
        # rollouts explore by sampling; the deterministic mean is act_inference / actor_mean_module
        default_interaction_type=InteractionType.RANDOM,
    ).to(device)
    if list(actor.log_prob_keys) != [LOG_PROB_KEY]:
        raise RuntimeError(f"this torchrl writes the log-prob to {actor.log_prob_keys}, expected {LOG_PROB_KEY!r}")
    critic = ValueOperator(ValueNet(obs_normalizer, mlp(obs_dim, 1, hidden, activation)),
                           in_keys=["observation"], out_keys=["state_value"]).to(device)
    return actor, critic, obs_normalizer


class ActorMean(nn.Module):
    """Raw observation [B, O] -> mean action [B, A]: the deterministic policy, normaliser included."""

    def __init__(self, actor_net: GaussianActorNet):
        super().__init__()
        self.normalizer = actor_net.normalizer
        self.net = actor_net.net

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.net(self.normalizer(obs))


def actor_mean_module(actor: ProbabilisticActor) -> ActorMean:
    """The actor's mean as a plain ``nn.Module`` (shares the actor's parameters; deepcopy before exporting)."""
    for m in actor.modules():
        if isinstance(m, GaussianActorNet):
            return ActorMean(m)
    raise TypeError("actor was not built by build_actor_critic (no GaussianActorNet inside)")
