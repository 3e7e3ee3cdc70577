"""Build the configured plug-ins of a run from its Hydra config, in data-flow order."""
from __future__ import annotations

from dataclasses import dataclass

import torch
from omegaconf import DictConfig, OmegaConf

from demobot.actuators.registry import ACTUATOR
from demobot.curricula.registry import CURRICULUM
from demobot.errors import ConfigError
from demobot.resets.registry import RESET
from demobot.rewards.base import RewardManager
from demobot.rewards.registry import REWARD_TERM
from demobot.scene.scene import Scene
from demobot.sim.factory import build_sim
from demobot.tasks.registry import TASK
from demobot.tasks.spec import TaskSpec


def as_dict(node) -> dict:
    return OmegaConf.to_container(node, resolve=True) if isinstance(node, DictConfig) else dict(node or {})


def resolve_device(device: str) -> str:
    if device == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    if device.startswith("cuda") and not torch.cuda.is_available():
        raise ConfigError(f"device={device}: CUDA is not available on this machine (use device=cpu or auto)")
    return device


def build_task(cfg) -> TaskSpec:
    if cfg.get("task") is None:
        raise ConfigError("no task selected: add +task=<name> (conf/task/: sync, async, single_one_step, "
                          "single_multi_step)")
    task = as_dict(cfg.task)
    try:
        return TASK.build(task)
    except ConfigError as e:
        msg = str(e)
        where = f"task '{task.get('task_name', '?')}'"
        raise ConfigError(msg if msg.startswith(where) else f"{where} (conf/task): {msg}") from None


@dataclass
class Components:
    task: TaskSpec
    scene: Scene
    sim: object
    actuator: object
    reset: object
    rewards: RewardManager
    curricula: dict
    generator: torch.Generator
    device: str


def load_or_build_scene(cfg, task: TaskSpec) -> Scene:
    """The task's scene: from ``scene_file`` (written by Scene.save, for machines without the URDF
    assets, e.g. the GPU machine) or built from example-robot-data."""
    path = cfg.get("scene_file")
    if path:
        scene = Scene.load(path)
        names = sorted(o.name for o in scene.info.objects), sorted(r.name for r in scene.info.robots)
        want = sorted(o.name for o in task.objects), sorted(r.name for r in task.robots)
        if names != want:
            raise ConfigError(f"scene_file {path}: objects/robots {names} are not task '{task.task_name}''s {want}")
        return scene
    from demobot.scene.builder import build_scene  # trimesh and the URDF assets: only where a scene is built

    return build_scene(task.scene_config())


def build_components(cfg, num_worlds: int, reset_cfg: dict | None = None) -> Components:
    task = build_task(cfg)
    scene = load_or_build_scene(cfg, task)
    device = resolve_device(cfg.get("device", "auto"))
    sim_cfg = {**as_dict(cfg.sim), "num_worlds": num_worlds}
    sim = build_sim(sim_cfg, scene, device=device)
    # on the simulator's device: a draw there needs no host-to-device copy (demobot/utils/rng.py)
    gen = torch.Generator(device=sim.device).manual_seed(int(cfg.seed))
    actuator = ACTUATOR.build(as_dict(cfg.actuator), info=scene.info, num_worlds=num_worlds,
                              device=str(sim.device), generator=gen)
    reset = RESET.build(reset_cfg or as_dict(cfg.reset), num_worlds=num_worlds, num_segments=max(1, task.sub_goals),
                        device=str(sim.device), generator=gen)
    terms = {name: REWARD_TERM.build(c) for name, c in as_dict(cfg.reward_term).items()}
    curricula = {name: CURRICULUM.build(c) for name, c in as_dict(cfg.get("curriculum") or {}).items()}
    return Components(task, scene, sim, actuator, reset, RewardManager(terms), curricula, gen, str(sim.device))
