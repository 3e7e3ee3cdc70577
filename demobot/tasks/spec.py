"""The task description the rest of DemoBot reads, validated from its config file."""
from __future__ import annotations

from dataclasses import dataclass, field

from demobot.errors import ConfigError
from demobot.scene.spec import ObjectPlacement, Physics, RobotMount, SceneConfig

STAGE_TYPES = ("reach", "grasp_and_lift", "goal")  # the report's table-2 stages


@dataclass
class SegmentSpec:
    """One temporal segment of the task: its keyframe label, stage type and the objects it moves.

    The hands that act in a segment are those that handle its objects (TaskSpec.hands).
    """

    label: str
    stage: str
    objects: list[str]


@dataclass
class TaskSpec:
    task_name: str
    robots: list[RobotMount]
    objects: list[ObjectPlacement]
    hands: dict[str, str]  # object -> robot that handles it
    segments: list[SegmentSpec] = field(default_factory=list)
    bonuses: list[str] = field(default_factory=list)  # task-specific bonuses: "sync", "switch"
    switch_segment: int | None = None  # async: the segment whose start is the switch phase
    demo: dict = field(default_factory=dict)  # the synthetic demonstration's script (stage demo)
    assembly: dict = field(default_factory=dict)  # {peg, hole, from, inserted}: for pose_refiner=peg_hole
    physics: Physics = field(default_factory=Physics)
    table_height: float = 0.75

    def scene_config(self, visual: bool = True) -> SceneConfig:
        return SceneConfig(robots=self.robots, objects=self.objects, physics=self.physics,
                           table_height=self.table_height, visual=visual)

    @property
    def sub_goals(self) -> int:
        return len(self.segments)

    def acting_hands(self, segment: int) -> list[str]:
        return sorted({self.hands[o] for o in self.segments[segment].objects})

    @property
    def bimanual(self) -> bool:
        return len(self.robots) == 2


def _require(cfg: dict, key: str, where: str):
    if key not in cfg or cfg[key] is None:
        raise ConfigError(f"{where}: missing field '{key}'")
    return cfg[key]


def build_task_spec(task_name: str, robots: list, objects: list, segments: list | None = None,
                    bonuses: list | None = None, physics: dict | None = None,
                    table_height: float = 0.75, switch_segment: int | None = None,
                    demo: dict | None = None, assembly: dict | None = None) -> TaskSpec:
    where = f"task '{task_name}'"
    try:
        mounts = [RobotMount(**{k: v for k, v in r.items()}) for r in robots]
    except TypeError as e:
        raise ConfigError(f"{where}: robots: {e}") from None
    names = [r.name for r in mounts]
    if len(set(names)) != len(names):
        raise ConfigError(f"{where}: robot names repeat: {names}")
    placements, hands = [], {}
    for o in objects:
        o = dict(o)
        name = _require(o, "name", f"{where}: objects[]")
        hand = o.pop("hand", None)
        if hand is not None and hand not in names:
            raise ConfigError(f"{where}: object '{name}' is handled by unknown robot '{hand}' (robots: {names})")
        hands[name] = hand
        try:
            placements.append(ObjectPlacement(**o))
        except TypeError as e:
            raise ConfigError(f"{where}: object '{name}': {e}") from None
    segs = []
    for i, s in enumerate(segments or []):
        try:
            seg = SegmentSpec(**s)
        except TypeError as e:
            raise ConfigError(f"{where}: segments[{i}]: {e}") from None
        if seg.stage not in STAGE_TYPES:
            raise ConfigError(f"{where}: segments[{i}].stage '{seg.stage}' is not one of {STAGE_TYPES}")
        for o in seg.objects:
            if o not in hands:
                raise ConfigError(f"{where}: segments[{i}] ({seg.label}) names unknown object '{o}' "
                                  f"(objects: {sorted(hands)})")
            if hands[o] is None:
                raise ConfigError(f"{where}: segments[{i}] ({seg.label}) moves '{o}', which no robot handles")
        segs.append(seg)
    if switch_segment is not None and not 0 < switch_segment < len(segs):
        raise ConfigError(f"{where}: switch_segment {switch_segment} is not a segment index in 1..{len(segs) - 1}")
    try:
        phys = Physics(**(physics or {}))
    except TypeError as e:
        raise ConfigError(f"{where}: physics: {e}") from None
    return TaskSpec(task_name=task_name, robots=mounts, objects=placements, hands=hands, segments=segs,
                    bonuses=list(bonuses or []), physics=phys, table_height=table_height,
                    switch_segment=switch_segment, demo=dict(demo or {}),
                    assembly=dict(assembly or {}))
