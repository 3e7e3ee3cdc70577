"""``python -m demobot``: the Hydra application. ``+task=<name>`` picks the task, ``stage=`` what runs."""
from __future__ import annotations

import logging
import sys
import traceback
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from demobot import plugin_loader
from demobot.errors import DemoBotError
from demobot.utils.io import FAILED, write_atomic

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
    hydra_cfg = HydraConfig.get()
    run_dir = Path(hydra_cfg.runtime.output_dir)
    if hydra_cfg.mode == RunMode.MULTIRUN:
        return _sweep_job(cfg, run_dir)
    try:
        return _run_and_print(cfg, run_dir)
    except DemoBotError as e:
        print(f"demobot: error: {e}", file=sys.stderr)
        sys.exit(2)


def _run_and_print(cfg: DictConfig, run_dir: Path):
    result = run(cfg, run_dir)
    print(OmegaConf.to_yaml(OmegaConf.create({k: v for k, v in result.items() if k != "final"})))
    return objective(result)


def objective(result: dict) -> float | None:
    """What a sweeper maximises (hydra/sweeper=optuna): mean sub-goals reached at the end of training
    (train and all stages), else the scene check's physics steps/s."""
    train = result.get("train", result) if result.get("stage") in ("train", "all") else None
    if train is not None and "objective" in train:
        return float(train["objective"])
    return result.get("physics_steps_per_s")


def _sweep_job(cfg: DictConfig, run_dir: Path):
    """One job of a ``-m`` sweep: a failure is written to ``<job>/FAILED`` and the sweep goes on.

    sys.exit in a job ends the whole sweep (the basic launcher stops; joblib's loky tears down the other
    workers mid-run), and an exception is re-raised by Hydra after the batch, a traceback and exit status 1
    for one bad job of many. So the job returns normally; the report shows what failed and why.
    """
    (run_dir / FAILED).unlink(missing_ok=True)  # a rerun into the same folder starts clean
    try:
        return _run_and_print(cfg, run_dir)
    except Exception as e:  # noqa: BLE001 -- any failure of one job must leave the other jobs running
        first = " ".join(f"{type(e).__name__}: {e}".split())  # one line: the report shows it as the reason
        detail = "" if isinstance(e, DemoBotError) else "\n\n" + traceback.format_exc()
        write_atomic(run_dir / FAILED, f"stage={cfg.get('stage')}: {first}\n{detail}")
        print(f"demobot: job failed ({run_dir / FAILED}): {first}", file=sys.stderr)
        log.error("job failed: %s", first)
        return None
