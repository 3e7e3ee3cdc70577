"""Build the residual environment of a run from its Hydra config and a processed-demo artifact."""
from __future__ import annotations

from demobot.components import as_dict, build_components
from demobot.envs.config import EnvConfig
from demobot.envs.prior import load_prior
from demobot.envs.residual_env import ResidualEnv


def make_env(cfg, num_envs: int, processed_dir, reset_cfg: dict | None = None) -> ResidualEnv:
    """``reset_cfg`` replaces the configured reset plug-in (eval always starts from s0)."""
    env_cfg = EnvConfig.from_dicts(as_dict(cfg.get("env")), as_dict(cfg.get("method")))
    comps = build_components(cfg, num_envs, reset_cfg=reset_cfg)
    prior = load_prior(processed_dir, comps.task, comps.scene.info.actuator_joint_names())
    return ResidualEnv(comps, prior, env_cfg)
