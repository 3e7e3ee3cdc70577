"""What a scene is made of: plain dataclasses filled from a task config (conf/task/*.yaml)."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class RobotMount:
    name: str  # "left" | "right" | "arm": prefix of every name of this robot in the scene
    arm: str  # key of demobot.robots.urdf.ARMS
    hand: str  # key of demobot.robots.urdf.HANDS
    base_pos: tuple[float, float, float] = (0.0, 0.0, 0.0)  # arm base on the table top, world frame
    base_yaw: float = 0.0  # rad about world z


@dataclass
class ObjectPlacement:
    name: str
    shape: str  # key of demobot.objects.SHAPES
    params: dict = field(default_factory=dict)
    pos: tuple[float, float] = (0.0, 0.0)  # x, y on the table top; z follows from the shape
    yaw: float = 0.0
    fixed: bool = False  # welded to the table (the single-arm one-step task's base)


@dataclass
class Physics:
    """MuJoCo options; defaults follow mjlab's manipulation settings (DESIGN.md)."""

    timestep: float = 0.005
    iterations: int = 10
    ls_iterations: int = 20
    impratio: float = 10.0
    cone: str = "elliptic"
    integrator: str = "implicitfast"
    # The contact softness of the objects' and the table's colliders, MuJoCo's geom solref [timeconst, dampratio]
    # and solimp [dmin, dmax, width]; null keeps MuJoCo's defaults ([0.02, 1], [0.9, 0.95, 0.001]). MuJoCo's contact
    # is a spring in acceleration units, so in newtons it is as soft as the body is light: under the defaults the
    # 22-g peg gives ~0.3 mm per newton, and a hand pressed it 5.8 mm into a wall of a hole with 1 mm of clearance
    # (docs/results/gpu_session40/). [0.01, 1] (the stiffest refsafe allows at 5 ms: 2 timesteps) and [0.95, 0.99,
    # 0.001] give ~9x less (tests/scene/test_peg_in_hole.py). The robots' colliders keep the defaults and decide
    # every contact they are in (their solmix), so a hand's grip is what it was: soft pads on rigid parts.
    object_solref: list[float] | None = None
    object_solimp: list[float] | None = None


@dataclass
class SceneConfig:
    robots: list[RobotMount]
    objects: list[ObjectPlacement] = field(default_factory=list)
    table_size: tuple[float, float] = (1.2, 1.6)  # x, y extent (m)
    table_height: float = 0.75
    physics: Physics = field(default_factory=Physics)
    visual: bool = True  # keep the robots' mesh visuals (off for throughput benchmarks)
    self_collision: bool = False  # links of one robot colliding with each other

    @classmethod
    def from_dict(cls, d: dict) -> "SceneConfig":
        d = dict(d)
        robots = [RobotMount(**r) for r in d.pop("robots")]
        objects = [ObjectPlacement(**o) for o in d.pop("objects", [])]
        physics = Physics(**d.pop("physics", {}))
        return cls(robots=robots, objects=objects, physics=physics, **d)
