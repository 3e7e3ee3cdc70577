"""Compose example-robot-data URDFs into one arm+hand chain, as URDF text.

The same text is loaded by pinocchio (kinematics, IK) and by MuJoCo (simulation), so both see exactly
the same kinematic tree. Composition: drop the arm's own gripper links, rename every link and joint
with a prefix, and weld the hand's root link to the arm's flange with a fixed joint.
"""
from __future__ import annotations

import copy
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

from demobot.errors import ConfigError
from demobot.robots.assets import resolve_package_uri, urdf_path


@dataclass(frozen=True)
class ArmSpec:
    """What DemoBot needs to know about an arm URDF beyond the file itself."""

    urdf: str  # key of demobot.robots.assets.URDFS
    flange: str  # link the hand is mounted on
    drop_links: tuple[str, ...] = ()  # the arm's own gripper
    home: tuple[float, ...] = ()  # arm joint angles of the home posture (rad)
    kp: tuple[float, ...] = ()  # Nm/rad per joint
    kd: tuple[float, ...] = ()
    armature: float = 0.1
    damping: float = 0.5


@dataclass(frozen=True)
class HandSpec:
    urdf: str
    root: str  # root link of the hand URDF
    fingertips: tuple[str, ...]  # links whose origins are the fingertips (thumb last)
    mount_xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)  # root pose in the flange frame
    mount_rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    home: tuple[float, ...] = ()
    effort: float = 0.7  # Nm per joint; the URDF's 15 Nm is not the real motor's
    kp: float = 3.0  # Nm/rad, PD gains of the position controller
    kd: float = 0.1  # Nm s/rad
    armature: float = 0.002  # reflected rotor inertia (kg m^2); keeps the explicit PD stable at 5 ms
    damping: float = 0.01
    # URDF joints that close the hand for a positive angle (the fingers' flexion, not their spread):
    # where env.hold_squeeze presses a held object and prior_replay --squeeze closes the hand
    flexion: tuple[str, ...] = ()


ARMS = {
    "panda": ArmSpec(
        urdf="panda",
        flange="panda_link8",
        drop_links=("panda_hand", "panda_hand_tcp", "panda_leftfinger", "panda_rightfinger"),
        home=(0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785),
        kp=(400.0,) * 4 + (150.0,) * 3, kd=(40.0,) * 4 + (15.0,) * 3,
    ),
    "ur3": ArmSpec(
        urdf="ur3", flange="tool0", home=(0.0, -1.571, 1.571, -1.571, -1.571, 0.0),
        kp=(300.0,) * 3 + (100.0,) * 3, kd=(30.0,) * 3 + (10.0,) * 3,
    ),
}

_ALLEGRO_TIPS = ("link_3.0_tip", "link_7.0_tip", "link_11.0_tip", "link_15.0_tip")
# The Allegro palm frame sits 95 mm above the wrist plate (its palm box spans z in [-0.095, 0]).
_ALLEGRO_HOME = (0.0, 0.2, 0.2, 0.2) * 3 + (0.6, 0.2, 0.2, 0.2)
# every finger's joints 1-3 and the thumb's 13-15; not the spread joints 0/4/8 nor the thumb's rotation 12
_ALLEGRO_FLEXION = tuple(f"joint_{k}.0" for k in (1, 2, 3, 5, 6, 7, 9, 10, 11, 13, 14, 15))
HANDS = {
    f"allegro_{side}": HandSpec(
        urdf=f"allegro_{side}", root="palm_link", fingertips=_ALLEGRO_TIPS,
        mount_xyz=(0.0, 0.0, 0.095), mount_rpy=(0.0, 0.0, 0.0), home=_ALLEGRO_HOME, flexion=_ALLEGRO_FLEXION,
    )
    for side in ("left", "right")
}


def load_urdf(name: str) -> ET.Element:
    """Parse a registered URDF; mesh URIs made absolute, Collada visuals swapped for the STL collision mesh.

    MuJoCo cannot read Collada (.dae); example-robot-data ships an STL of the same link for collision.
    """
    path = urdf_path(name)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise ConfigError(f"malformed URDF {path}: {e}") from None
    for mesh in root.iter("mesh"):
        p = resolve_package_uri(mesh.get("filename", ""))
        if p.suffix.lower() == ".dae":
            stl = Path(str(p).replace("/visual/", "/collision/")).with_suffix(".stl")
            p = stl
        if not p.is_file():
            raise ConfigError(f"{path}: mesh file missing: {p}")
        mesh.set("filename", str(p))
    return root


def _drop_links(root: ET.Element, names: tuple[str, ...]) -> None:
    names = set(names)
    for el in list(root):
        if el.tag == "link" and el.get("name") in names:
            root.remove(el)
        elif el.tag == "joint" and el.find("child").get("link") in names:
            root.remove(el)
        elif el.tag == "transmission" or el.tag == "gazebo":
            root.remove(el)


def _prefix(root: ET.Element, prefix: str) -> None:
    for el in root.iter():
        if el.tag in ("link", "joint") and "name" in el.attrib:
            el.set("name", prefix + el.get("name"))
        elif el.tag in ("parent", "child") and "link" in el.attrib:
            el.set("link", prefix + el.get("link"))
        elif el.tag == "mimic" and "joint" in el.attrib:
            el.set("joint", prefix + el.get("joint"))


def _strip_world_link(root: ET.Element) -> None:
    """Some URDFs (UR3) weld their base to a 'world' link; the scene places the base itself."""
    for el in list(root):
        if el.tag == "link" and el.get("name") == "world":
            root.remove(el)
        elif el.tag == "joint" and el.find("parent").get("link") == "world":
            root.remove(el)


@dataclass
class ChainNames:
    """Names (prefixed) of the parts of a composed chain that the rest of DemoBot looks up."""

    prefix: str
    arm_joints: list[str] = field(default_factory=list)
    hand_joints: list[str] = field(default_factory=list)
    base_link: str = ""
    flange: str = ""
    palm: str = ""
    fingertips: list[str] = field(default_factory=list)
    effort: dict[str, float] = field(default_factory=dict)  # URDF <limit effort>, Nm
    velocity: dict[str, float] = field(default_factory=dict)  # URDF <limit velocity>, rad/s

    @property
    def joints(self) -> list[str]:
        return self.arm_joints + self.hand_joints


def _movable_joints(root: ET.Element) -> list[str]:
    return [j.get("name") for j in root.iter("joint") if j.get("type") in ("revolute", "continuous", "prismatic")]


def compose_chain(arm: str, hand: str, prefix: str = "") -> tuple[str, ChainNames]:
    """URDF text of arm ``arm`` with hand ``hand`` on its flange, every name prefixed with ``prefix``."""
    if arm not in ARMS:
        raise ConfigError(f"unknown arm '{arm}': available {sorted(ARMS)}")
    if hand not in HANDS:
        raise ConfigError(f"unknown hand '{hand}': available {sorted(HANDS)}")
    a, h = ARMS[arm], HANDS[hand]
    arm_root, hand_root = load_urdf(a.urdf), load_urdf(h.urdf)
    _drop_links(arm_root, a.drop_links)
    _strip_world_link(arm_root)
    _drop_links(hand_root, ())
    names = ChainNames(prefix=prefix)
    names.arm_joints = [prefix + n for n in _movable_joints(arm_root)]
    names.hand_joints = [prefix + n for n in _movable_joints(hand_root)]
    for root in (arm_root, hand_root):
        for j in root.iter("joint"):
            lim = j.find("limit")
            if lim is not None:
                names.effort[prefix + j.get("name")] = float(lim.get("effort", "inf"))
                names.velocity[prefix + j.get("name")] = float(lim.get("velocity", "inf"))
    _prefix(arm_root, prefix)
    _prefix(hand_root, prefix)
    children = {j.find("child").get("link") for j in arm_root.iter("joint")}
    names.base_link = next(k.get("name") for k in arm_root.iter("link") if k.get("name") not in children)
    names.flange, names.palm = prefix + a.flange, prefix + h.root
    names.fingertips = [prefix + t for t in h.fingertips]

    robot = ET.Element("robot", name=f"{prefix}{arm}_{hand}")
    for el in list(arm_root) + list(hand_root):
        if el.tag in ("link", "joint", "material"):
            robot.append(copy.deepcopy(el))
    mount = ET.SubElement(robot, "joint", name=f"{prefix}hand_mount", type="fixed")
    ET.SubElement(mount, "parent", link=names.flange)
    ET.SubElement(mount, "child", link=names.palm)
    ET.SubElement(mount, "origin", xyz=" ".join(map(repr, h.mount_xyz)), rpy=" ".join(map(repr, h.mount_rpy)))
    return ET.tostring(robot, encoding="unicode"), names


def home_posture(arm: str, hand: str) -> list[float]:
    return list(ARMS[arm].home) + list(HANDS[hand].home)
