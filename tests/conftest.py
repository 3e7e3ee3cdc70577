import os
import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MUJOCO_GL", "egl")


def task_config(name: str) -> dict:
    return OmegaConf.to_container(OmegaConf.load(ROOT / "conf" / "task" / f"{name}.yaml"), resolve=True)


@pytest.fixture(scope="session")
def builtin():
    from demobot import plugin_loader

    plugin_loader.load_builtin()
    return plugin_loader


@pytest.fixture(scope="session")
def sync_task(builtin):
    from demobot.tasks.registry import TASK

    return TASK.build(task_config("sync"))


@pytest.fixture(scope="session")
def sync_scene(sync_task):
    from demobot.scene.builder import build_scene

    return build_scene(sync_task.scene_config())


@pytest.fixture(scope="session")
def single_scene(builtin):
    from demobot.scene.builder import build_scene
    from demobot.tasks.registry import TASK

    return build_scene(TASK.build(task_config("single_multi_step")).scene_config())


@pytest.fixture(scope="session")
def sync_demo(sync_task, tmp_path_factory):
    """A short synthetic sync demo (about 75 frames at the task's 640x480 camera), rendered once per session."""
    return short_demo(sync_task, tmp_path_factory.mktemp("d") / "sync")


@pytest.fixture(scope="session")
def async_processed(builtin, tmp_path_factory):
    """The processed artifact of a short async demo (the sync fixtures' way), for what only async has (a release)."""
    from demobot.stages.process import run_process
    from demobot.tasks.registry import TASK

    demo = short_demo(TASK.build(task_config("async")), tmp_path_factory.mktemp("d") / "async")
    out = tmp_path_factory.mktemp("processed_async")
    cfg = compose_config("+task=async", f"process.demo_dir={demo.root}", f"process.out_dir={out}")
    return run_process(cfg, out)["artifact"]


def short_demo(task, root):
    """``task``'s synthetic demo with every phase shortened (about 75 frames for sync), rendered to ``root``."""
    from demobot.demo.format import open_demo
    from demobot.demo.synthetic.generate import generate_demo

    fast = {"durations": {"start": 0.2, "reach": 0.4, "grasp_and_lift": 0.6, "goal": 0.4, "hold": 0.1}}
    return open_demo(generate_demo(task, root, {**task.demo, **fast}, progress=False))


def compose_config(*overrides):
    """The run config as `python -m demobot <overrides>` would see it (outside a Hydra app)."""
    from hydra import compose, initialize_config_dir

    from demobot.app import CONF_DIR

    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        return compose("config", overrides=list(overrides))


@pytest.fixture(scope="session")
def sync_processed(sync_demo, tmp_path_factory):
    """The processed artifact of the short sync demo (stage process, in-process), about 20 s once."""
    from demobot.stages.process import run_process

    out = tmp_path_factory.mktemp("processed")
    cfg = compose_config("+task=sync", f"process.demo_dir={sync_demo.root}", f"process.out_dir={out}")
    return run_process(cfg, out)["artifact"]
