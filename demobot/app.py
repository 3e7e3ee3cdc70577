"""``python -m demobot``: the Hydra application. ``+task=<name>`` picks the task, ``stage=`` what runs."""
from __future__ import annotations

import logging
import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from demobot import plugin_loader
from demobot.errors import DemoBotError

log = logging.getLogger("demobot")
# conf/ sits beside the package (design card layout); an absolute path keeps Hydra from reading it as a module.
CONF_DIR = str(Path(__file__).resolve().parent.parent / "conf")


def run(cfg: DictConfig, run_dir: Path) -> dict:
    plugin_loader.load_all(cfg.plugins.modules, cfg.plugins.paths)
    from demobot.stages import STAGES, get_stage

    if cfg.stage not in STAGES:
        raise DemoBotError(f"unknown stage '{cfg.stage}': available {sorted(STAGES)}")
    result = get_stage(cfg.stage)(cfg, run_dir)
    log.info("%s done: %s", cfg.stage, run_dir)
    return result


@hydra.main(version_base="1.3", config_path=CONF_DIR, config_name="config")
def main(cfg: DictConfig):
    try:
        run_dir = Path(HydraConfig.get().runtime.output_dir)
        result = run(cfg, run_dir)
        print(OmegaConf.to_yaml(OmegaConf.create({k: v for k, v in result.items() if k != "final"})))
        return result.get("physics_steps_per_s")
    except DemoBotError as e:
        print(f"demobot: error: {e}", file=sys.stderr)
        sys.exit(2)
