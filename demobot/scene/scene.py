"""A compiled scene: the MuJoCo model, its index maps, and the config it was built from.

Kept free of the builder's dependencies (trimesh, the URDF assets), so a machine that only simulates
(the GPU machine) can load a scene file written by :meth:`Scene.save`.
"""
from __future__ import annotations

from dataclasses import dataclass

import mujoco

from demobot.errors import ConfigError
from demobot.scene.info import SceneInfo
from demobot.scene.spec import SceneConfig


@dataclass
class Scene:
    model: mujoco.MjModel
    spec: mujoco.MjSpec | None  # None for a scene loaded from a file
    info: SceneInfo
    config: SceneConfig

    def save(self, path) -> None:
        """One file with the compiled model and its index maps, for machines without the URDF assets."""
        import pickle
        import tempfile
        from pathlib import Path

        path = Path(path)
        with tempfile.TemporaryDirectory() as tmp:
            mjb = Path(tmp) / "m.mjb"
            mujoco.mj_saveModel(self.model, str(mjb), None)
            blob = {"format": "demobot-scene-1", "mjb": mjb.read_bytes(), "info": self.info, "config": self.config}
        tmp_path = path.with_suffix(path.suffix + ".tmp")
        tmp_path.write_bytes(pickle.dumps(blob))
        tmp_path.replace(path)  # atomic: never a half-written scene file

    @classmethod
    def load(cls, path) -> "Scene":
        import pickle
        import tempfile
        from pathlib import Path

        try:
            blob = pickle.loads(Path(path).read_bytes())
        except (OSError, pickle.UnpicklingError, EOFError) as e:
            raise ConfigError(f"scene file {path}: cannot be read ({e})") from None
        if not isinstance(blob, dict) or blob.get("format") != "demobot-scene-1":
            raise ConfigError(f"scene file {path}: not a DemoBot scene file")
        with tempfile.TemporaryDirectory() as tmp:
            mjb = Path(tmp) / "m.mjb"
            mjb.write_bytes(blob["mjb"])
            model = mujoco.MjModel.from_binary_path(str(mjb))
        return cls(model=model, spec=None, info=blob["info"], config=blob["config"])
