"""Registry ``task``.

Contract: built from a ``conf/task/*.yaml`` mapping; returns a :class:`~demobot.tasks.spec.TaskSpec`
that names its robots and objects, says which hand acts on which object, and turns into a
:class:`~demobot.scene.spec.SceneConfig` with ``scene_config()``.
"""
from demobot.registry import Registry
from demobot.tasks.spec import TaskSpec

TASK = Registry("task", "build(task config) -> TaskSpec (robots, objects, segments) with scene_config()", base=TaskSpec)
