"""Learning-rate rules for PPO."""
from __future__ import annotations

import torch


def adaptive_kl_lr(lr: float, kl: float, desired_kl: float, factor: float = 1.5, min_lr: float = 1e-5,
                   max_lr: float = 1e-2) -> float:
    """rsl_rl's adaptive schedule: shrink the step when the policy moved too far, grow it when it barely moved.

    ``kl`` is the mean Gaussian KL between the rollout policy and the current one on a minibatch.
    ``kl > 2 desired`` -> ``max(lr / factor, min_lr)``; ``0 < kl < desired / 2`` -> ``min(lr * factor, max_lr)``;
    otherwise ``lr`` unchanged (as in rsl_rl, ``kl == 0``, an unchanged policy, is no reason to grow).
    """
    # one rule for both paths: the device version in float64 gives Python's float arithmetic exactly
    out = adaptive_kl_lr_(torch.tensor(lr, dtype=torch.float64), torch.tensor(kl, dtype=torch.float64), desired_kl,
                          factor, min_lr, max_lr)
    return float(out)


def adaptive_kl_lr_(lr: torch.Tensor, kl: torch.Tensor, desired_kl: float, factor: float = 1.5,
                    min_lr: float = 1e-5, max_lr: float = 1e-2) -> torch.Tensor:
    """:func:`adaptive_kl_lr`'s rule on the device, written into the 0-dim ``lr`` in place and returned.

    No value leaves the device (``torch.where`` instead of ``if``), so it runs inside a captured CUDA graph.
    The KL is compared in float64, as the float rule compares ``kl.item()``; a float64 ``lr`` then follows
    the float rule's numbers exactly.
    """
    kl = kl.to(torch.float64)
    shrink = (lr / factor).clamp(min=min_lr)
    grow = (lr * factor).clamp(max=max_lr)
    new = torch.where(kl > 2.0 * desired_kl, shrink,
                      torch.where((kl > 0.0) & (kl < desired_kl / 2.0), grow, lr))
    return lr.copy_(new)
