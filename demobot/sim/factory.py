"""``sim=auto``: mujoco_warp where CUDA is available, else CPU MuJoCo; and the one place sims are built."""
from __future__ import annotations

import torch

from demobot.sim.registry import SIM

_WARP_ONLY = ("nconmax", "njmax", "graph")
_CPU_ONLY = ("nthread",)


def _auto(scene, num_worlds: int = 1, device: str = "auto", **params):
    cuda = torch.cuda.is_available() and device in ("auto", "cuda") or str(device).startswith("cuda")
    if cuda:
        return SIM.get("mujoco_warp")(scene, num_worlds, "cuda" if device == "auto" else device,
                                      **{k: v for k, v in params.items() if k not in _CPU_ONLY})
    return SIM.get("mujoco")(scene, num_worlds, "cpu", **{k: v for k, v in params.items() if k not in _WARP_ONLY})


SIM.register("auto", _auto)


def build_sim(cfg: dict, scene, device: str = "auto"):
    """Build the configured sim; ``device`` comes from the run's top-level ``device`` setting."""
    cfg = dict(cfg)
    if cfg.get("name") == "auto":
        return SIM.build(cfg, scene=scene, device=device)
    return SIM.build(cfg, scene=scene, device="cuda" if device == "auto" and torch.cuda.is_available()
                     else ("cpu" if device == "auto" else device))
