"""Running mean/variance normaliser (rsl_rl's ``EmpiricalNormalization``, exact batch merge).

The statistics are buffers, so they travel with ``state_dict`` and with an exported policy; ``forward``
is plain tensor arithmetic so the module scripts, traces and exports to ONNX as it is.
"""
from __future__ import annotations

import torch
from torch import nn


class EmpiricalNormalizer(nn.Module):
    """``y = (x - mean) / sqrt(var + eps)`` with ``mean``/``var`` the running population statistics.

    Args:
        shape: feature size F; inputs are ``[..., F]``.
        eps: added to the variance, so a constant feature maps to ``x - mean`` scaled by ``1/sqrt(eps)``
            at most instead of dividing by zero (rsl_rl's 1e-2).
        until: stop updating once this many samples were seen (``None``: never stop).
        clip: ``forward`` clamps its output to [-clip, clip] (``None``: no clamp; rl_games clips at 5, legged_gym
            at 100): one state far outside the statistics, e.g. a peg spun in a jammed grasp, otherwise feeds the
            networks hundreds of standard deviations, where the normaliser's smallest move changes their output.

    Buffers: ``mean`` [F], ``var`` [F] (float32, population variance), ``count`` [] (int64 samples seen).
    Before the first :meth:`update` the map is ``x / sqrt(1 + eps)``.
    """

    def __init__(self, shape: int, eps: float = 1e-2, until: int | None = None, clip: float | None = None):
        super().__init__()
        if clip is not None and clip <= 0:
            raise ValueError(f"clip must be positive or None, got {clip}")
        self.eps = float(eps)
        self.until = until
        self.clip = float("inf") if clip is None else float(clip)  # a float attribute: scripts and exports as it is
        self.register_buffer("mean", torch.zeros(shape))
        self.register_buffer("var", torch.ones(shape))
        self.register_buffer("count", torch.zeros((), dtype=torch.long))

    @property
    def std(self) -> torch.Tensor:
        """``sqrt(var + eps)`` [F]: the scale ``forward`` divides by."""
        return torch.sqrt(self.var + self.eps)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """``x`` [..., F] -> normalised [..., F] (clamped to +-clip)."""
        z = self._z(x)
        return z if self.clip == float("inf") else z.clamp(-self.clip, self.clip)

    def z_max(self, x: torch.Tensor) -> torch.Tensor:
        """[] the largest |normalised| component of ``x`` [..., F] before any clamp (a device scalar)."""
        return self._z(x).abs().amax()

    def _z(self, x: torch.Tensor) -> torch.Tensor:
        return (x - self.mean) / torch.sqrt(self.var + self.eps)

    def inverse(self, y: torch.Tensor) -> torch.Tensor:
        """Normalised ``y`` [..., F] -> ``y * sqrt(var + eps) + mean`` [..., F] (exact inverse of forward)."""
        return y * torch.sqrt(self.var + self.eps) + self.mean

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        """Merge the batch ``x`` [B, F] (or [..., F]) into the running statistics.

        Chan et al.'s parallel merge of (count, mean, M2), done in float64 so millions of samples do not
        drift; the result equals the population mean/variance of everything seen so far.
        """
        if self.until is not None and int(self.count) >= self.until:
            return
        x = x.detach().reshape(-1, self.mean.shape[0]).to(torch.float64)
        n_b = x.shape[0]
        if n_b == 0:
            return
        mean_b = x.mean(0)
        var_b = x.var(0, correction=0)
        n_a = self.count.to(torch.float64)
        n = n_a + n_b
        mean_a, var_a = self.mean.to(torch.float64), self.var.to(torch.float64)
        delta = mean_b - mean_a
        mean = mean_a + delta * (n_b / n)
        m2 = var_a * n_a + var_b * n_b + delta.square() * (n_a * n_b / n)
        self.mean.copy_(mean)
        self.var.copy_(m2 / n)
        self.count += n_b
