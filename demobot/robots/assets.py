"""Locate the robot descriptions shipped by the `example-robot-data` package.

example-robot-data installs through cmeel under ``<site-packages>/cmeel.prefix/share/example-robot-data``;
URDFs there refer to meshes as ``package://example-robot-data/robots/...``. ``DEMOBOT_ROBOT_ASSETS`` may
point at another copy of that ``robots`` folder.
"""
from __future__ import annotations

import os
import site
import sys
from functools import lru_cache
from pathlib import Path

from demobot.errors import ConfigError

# Registered robot descriptions: name -> URDF path relative to example-robot-data's robots/ folder.
URDFS = {
    "panda": "panda_description/urdf/panda.urdf",
    "ur3": "ur_description/urdf/ur3_robot.urdf",
    "allegro_left": "allegro_hand_description/urdf/allegro_left_hand.urdf",
    "allegro_right": "allegro_hand_description/urdf/allegro_right_hand.urdf",
}


@lru_cache(maxsize=1)
def robots_dir() -> Path:
    """The example-robot-data ``robots`` folder; a one-line error if it is not installed."""
    env = os.environ.get("DEMOBOT_ROBOT_ASSETS")
    candidates = [Path(env)] if env else []
    roots = list(sys.path) + site.getsitepackages() + [site.getusersitepackages()]
    candidates += [Path(r) / "cmeel.prefix/share/example-robot-data/robots" for r in roots if r]
    for c in candidates:
        if (c / URDFS["panda"]).is_file():
            return c
    where = f"DEMOBOT_ROBOT_ASSETS={env}" if env else "site-packages/cmeel.prefix/share/example-robot-data"
    raise ConfigError(f"robot assets not found ({where}): install them with `pip install example-robot-data`")


def urdf_path(name: str) -> Path:
    if name not in URDFS:
        raise ConfigError(f"unknown robot '{name}': available {sorted(URDFS)}")
    path = robots_dir() / URDFS[name]
    if not path.is_file():
        raise ConfigError(f"robot asset missing: {path}")
    return path


def resolve_package_uri(uri: str) -> Path:
    """``package://example-robot-data/robots/x`` -> absolute path under :func:`robots_dir`."""
    prefix = "package://example-robot-data/robots/"
    if uri.startswith(prefix):
        return robots_dir() / uri[len(prefix):]
    return Path(uri)
