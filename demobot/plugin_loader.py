"""Every registry by kind, the built-in plug-in modules, and loading of third-party plug-ins.

Third-party plug-ins register through the entry-point group ``demobot.plugins`` (each entry point
names a module to import) or through the config list ``plugins.modules``. A plug-in that fails to
import is reported with a warning naming it; it does not stop runs that do not use it.
"""
from __future__ import annotations

import importlib
import sys
import warnings
from importlib import metadata

from demobot.actuators.registry import ACTUATOR
from demobot.curricula.registry import CURRICULUM
from demobot.hands.registry import HAND_ESTIMATOR
from demobot.objects.registry import OBJECT_ESTIMATOR, POSE_REFINER
from demobot.resets.registry import RESET
from demobot.retarget.registry import ARM_IK, RETARGETER
from demobot.rewards.registry import REWARD_TERM
from demobot.segment.registry import SEGMENTER
from demobot.sim.registry import SIM
from demobot.tasks.registry import TASK

REGISTRIES = {
    "hand_estimator": HAND_ESTIMATOR, "object_estimator": OBJECT_ESTIMATOR, "pose_refiner": POSE_REFINER,
    "retargeter": RETARGETER, "arm_ik": ARM_IK, "segmenter": SEGMENTER, "sim": SIM, "reset": RESET,
    "reward_term": REWARD_TERM, "curriculum": CURRICULUM, "actuator": ACTUATOR, "task": TASK,
}

# Importing these registers DemoBot's own plug-ins; none imports a heavy optional dependency at
# module level (those are imported inside the plug-in that needs them).
BUILTIN_MODULES = (
    "demobot.sim.mujoco_cpu", "demobot.sim.mujoco_warp", "demobot.sim.factory",
    "demobot.actuators.ideal_pd", "demobot.actuators.dc_motor",
    "demobot.resets.initial", "demobot.resets.success_gated",
    "demobot.rewards.terms",
    "demobot.curricula.threshold_anneal", "demobot.curricula.pre_grasp",
    "demobot.tasks.assembly",
    "demobot.segment.keyframe",
    "demobot.objects.refine_none", "demobot.objects.refine_peg_hole", "demobot.objects.icp", "demobot.objects.foundationpose_import",
    "demobot.hands.synthetic", "demobot.hands.mediapipe_hands", "demobot.hands.wilor_import",
    "demobot.retarget.arm_dls", "demobot.retarget.arm_collision", "demobot.retarget.hand_ik",
)
ENTRY_POINT_GROUP = "demobot.plugins"
_loaded: set[str] = set()


UNAVAILABLE: dict[str, str] = {}  # built-in plug-in module -> the missing third-party package


def load_builtin() -> None:
    """Import DemoBot's own plug-ins. One whose third-party dependency is not installed (the GPU machine
    has no scipy, trimesh, OpenCV, pinocchio) is skipped with a warning: runs that do not use it go on."""
    for m in BUILTIN_MODULES:
        if m in UNAVAILABLE:
            continue
        try:
            importlib.import_module(m)
        except ModuleNotFoundError as e:
            if e.name is None or e.name.split(".")[0] == "demobot":
                raise
            UNAVAILABLE[m] = e.name
            warnings.warn(f"built-in plug-in module {m} unavailable: no module named '{e.name}'", stacklevel=2)


def _import_plugin(module: str, source: str) -> None:
    if module in _loaded:
        return
    try:
        importlib.import_module(module)
        _loaded.add(module)
    except Exception as e:  # a broken third-party plug-in must not break unrelated runs
        warnings.warn(f"plug-in module '{module}' ({source}) failed to load and is skipped: "
                      f"{type(e).__name__}: {e}", stacklevel=2)


def load_entry_points() -> None:
    for ep in metadata.entry_points(group=ENTRY_POINT_GROUP):
        _import_plugin(ep.value.split(":")[0], f"entry point '{ep.name}' of {ENTRY_POINT_GROUP}")


def load_all(modules=(), paths=()) -> None:
    """Built-ins, then entry points, then ``modules`` (after putting ``paths`` on sys.path)."""
    load_builtin()
    for p in paths or ():
        if p and str(p) not in sys.path:
            sys.path.insert(0, str(p))
    load_entry_points()
    for m in modules or ():
        _import_plugin(str(m), "plugins.modules")
