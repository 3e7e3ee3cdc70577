"""``task.name=assembly``: the report's peg-in-hole assembly tasks (sync, async and the single-arm variants)."""
from demobot.tasks.registry import TASK
from demobot.tasks.spec import build_task_spec

TASK.register("assembly", build_task_spec)
