"""Parametric task objects: a visual mesh of convex pieces, primitive colliders and keypoints.

``pieces`` are the exact shape (convex prisms around a round hole for the base): they make the visual
mesh and give the mass and inertia. The simulator collides the objects through ``colliders``, boxes
and cylinders, because MuJoCo Warp runs a mesh collider through GJK/EPA with a mesh support function
and every convex piece is one more geom in the broad phase (17 for the base, 5 as boxes). Keypoints
follow the report (sec. 4.2): three points on the principal axis of an axis-symmetric object,
otherwise the corners of its bounding box. Object frame: origin at the centre of the bottom face,
z up along the object's axis.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import trimesh

from demobot.errors import ConfigError
from demobot.scene.colliders import Primitive

_IDENTITY = (1.0, 0.0, 0.0, 0.0)


@dataclass
class ObjectAsset:
    name: str
    pieces: list[trimesh.Trimesh]  # convex pieces of the exact shape (visual, mass), object frame, metres
    keypoints: np.ndarray  # [K, 3] in the object frame
    axis_symmetric: bool
    density: float = 500.0  # kg/m^3 (PLA prints at ~20 % infill weigh about this)
    params: dict = field(default_factory=dict)
    axis: np.ndarray | None = None  # [2,3] object frame: the shaft (bottom, top) or the hole (floor, mouth)
    colliders: list[Primitive] = field(default_factory=list)  # what the simulator collides, object frame

    @property
    def visual(self) -> trimesh.Trimesh:
        return trimesh.util.concatenate(self.pieces)

    @property
    def bottom(self) -> float:
        return float(min(p.bounds[0, 2] for p in self.pieces))


def _axis_keypoints(length: float) -> np.ndarray:
    return np.array([[0.0, 0.0, 0.0], [0.0, 0.0, length / 2], [0.0, 0.0, length]])


def _corners(lo, hi) -> np.ndarray:
    """The 8 corners of the axis-aligned box between two corners (object frame)."""
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])], float)


def _box_corners(size) -> np.ndarray:
    """The corners of a box of ``size`` standing on the object frame's origin."""
    sx, sy, sz = size
    return _corners([-sx / 2, -sy / 2, 0.0], [sx / 2, sy / 2, sz])


def _cylinder(radius: float, length: float, sections: int = 24) -> trimesh.Trimesh:
    m = trimesh.creation.cylinder(radius=radius, height=length, sections=sections)
    m.apply_translation([0, 0, length / 2])
    return m


def _box_collider(lo, hi) -> Primitive:
    """An axis-aligned box between two corners (object frame)."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return Primitive("box", tuple(((lo + hi) / 2).tolist()), _IDENTITY, tuple(((hi - lo) / 2).tolist()))


def _cylinder_collider(radius: float, z0: float, z1: float) -> Primitive:
    # A cylinder, not a capsule: an upright peg must stand on its flat end as the real one does.
    return Primitive("cylinder", (0.0, 0.0, float(z0 + z1) / 2), _IDENTITY, (float(radius), float(z1 - z0) / 2))


def peg(name: str, radius: float = 0.012, length: float = 0.10, **kw) -> ObjectAsset:
    _positive(name, radius=radius, length=length)
    return ObjectAsset(name, [_cylinder(radius, length)], _axis_keypoints(length), True,
                       axis=np.array([[0, 0, 0], [0, 0, length]], float),
                       colliders=[_cylinder_collider(radius, 0.0, length)], **kw)


def handle(name: str, radius: float = 0.012, length: float = 0.10, grip_size=(0.10, 0.03, 0.03), **kw) -> ObjectAsset:
    """A peg-like shaft (inserted end at z=0) with a cross bar on top that a hand can hold."""
    _positive(name, radius=radius, length=length)
    grip = trimesh.creation.box(extents=grip_size)
    grip.apply_translation([0, 0, length + grip_size[2] / 2])
    gx, gy, gz = grip_size
    colliders = [_cylinder_collider(radius, 0.0, length),
                 _box_collider([-gx / 2, -gy / 2, length], [gx / 2, gy / 2, length + gz])]
    return ObjectAsset(name, [_cylinder(radius, length), grip], _axis_keypoints(length + grip_size[2]), True,
                       axis=np.array([[0, 0, 0], [0, 0, length]], float), colliders=colliders, **kw)


def base_with_hole(
    name: str, size=(0.08, 0.08, 0.05), peg_radius: float = 0.012, clearance: float = 0.001,
    hole_depth: float = 0.04, sectors: int = 16, tab=None, post=None, **kw,
) -> ObjectAsset:
    """A block with a blind round hole of radius ``peg_radius + clearance`` in the top face.

    ``tab`` ([x, y, z] size, optional) adds a bar that sticks out of the block's +y face, centred in x, on
    the table: a grip a hand can hold from above while the hole stays free (sync's in-air insertion). The
    object frame stays at the hole (the block's centre); the keypoints become the corners of the whole
    bounding box. ``post`` ([x, y, z] size, needs ``tab``) stands a narrow upright post on the table at the
    tab's far end, flush with it: a handle as narrow as the peg both ways, so an Allegro hand's thumb and
    fingers oppose across it in a top-down grasp (they cannot across a long bar, whatever its width).

    The visual hole wall is ``sectors`` convex prisms, each the part of the block's square footprint that
    lies in one angular sector and outside that sector's chord of the hole circle; a slab closes the
    bottom. It collides as boxes: the slab and four walls around a square opening whose inscribed circle
    is the hole (see _hole_walls).
    """
    sx, sy, sz = size
    r = peg_radius + clearance
    _positive(name, size_x=sx, size_y=sy, size_z=sz, hole_radius=r, hole_depth=hole_depth)
    if 2 * r >= min(sx, sy) - 0.004:
        raise ConfigError(f"object '{name}': hole radius {r:.4f} m leaves no wall in a {sx}x{sy} m base")
    if hole_depth >= sz:
        raise ConfigError(f"object '{name}': hole_depth {hole_depth} must be below the base height {sz}")
    floor = sz - hole_depth
    slab = trimesh.creation.box(extents=[sx, sy, floor])
    slab.apply_translation([0, 0, floor / 2])
    pieces = [slab]
    half = np.array([sx / 2, sy / 2])
    corners = [np.array(c) * half for c in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    for k in range(sectors):
        a0, a1 = 2 * math.pi * k / sectors, 2 * math.pi * (k + 1) / sectors
        pts = [r * np.array([math.cos(a0), math.sin(a0)]), r * np.array([math.cos(a1), math.sin(a1)])]
        pts += [_ray_to_box(a0, half), _ray_to_box(a1, half)]
        pts += [c for c in corners if _angle_in(math.atan2(c[1], c[0]), a0, a1)]
        xy = np.array(pts)
        verts = np.concatenate([np.c_[xy, np.full(len(xy), floor)], np.c_[xy, np.full(len(xy), sz)]])
        pieces.append(trimesh.convex.convex_hull(verts))
    colliders = [_box_collider([-sx / 2, -sy / 2, 0.0], [sx / 2, sy / 2, floor]), *_hole_walls(half, r, floor, sz)]
    keypoints = _box_corners(size)
    if tab is not None:
        tx, ty, tz = _tab_size(name, tab, sx)
        # the post (if any) takes the tab's last py metres, so no volume is counted twice in the mass
        px, py, pz = _post_size(name, post, ty) if post is not None else (0.0, 0.0, 0.0)
        parts = [([-tx / 2, sy / 2, 0.0], [tx / 2, sy / 2 + ty - py, tz])]
        if post is not None:
            parts.append(([-px / 2, sy / 2 + ty - py, 0.0], [px / 2, sy / 2 + ty, pz]))
        for lo, hi in parts:
            pieces.append(trimesh.creation.box(bounds=[lo, hi]))
            colliders.append(_box_collider(lo, hi))
        keypoints = _corners([-sx / 2, -sy / 2, 0.0], [sx / 2, sy / 2 + ty, max(sz, tz, pz)])
    elif post is not None:
        raise ConfigError(f"object '{name}': a post stands on the tab's end: set tab as well")
    return ObjectAsset(name, pieces, keypoints, False, params={"hole_radius": r, "hole_top": sz},
                       axis=np.array([[0, 0, floor], [0, 0, sz]], float), colliders=colliders, **kw)


def _xyz_size(name: str, field: str, value) -> tuple[float, float, float]:
    """A part's [x, y, z] size in metres from the config, each positive."""
    try:
        x, y, z = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ConfigError(f"object '{name}': {field} must be its [x, y, z] size in metres, got {value!r}") from None
    _positive(name, **{f"{field}_x": x, f"{field}_y": y, f"{field}_z": z})
    return x, y, z


def _tab_size(name: str, tab, block_x: float) -> tuple[float, float, float]:
    tx, ty, tz = _xyz_size(name, "tab", tab)
    if tx > block_x:
        raise ConfigError(f"object '{name}': tab x size {tx} is wider than the block ({block_x})")
    return tx, ty, tz


def _post_size(name: str, post, tab_y: float) -> tuple[float, float, float]:
    px, py, pz = _xyz_size(name, "post", post)
    if py >= tab_y:
        raise ConfigError(f"object '{name}': post y size {py} leaves nothing of the tab ({tab_y}) to join it to the block")
    return px, py, pz


def _hole_walls(half: np.ndarray, r: float, z0: float, z1: float) -> list[Primitive]:
    """Four boxes around a square opening of half-width ``r`` (the hole radius), from z0 to z1.

    The opening's inscribed circle is the round hole, so a peg that fits the round hole (radius below
    ``r``) fits the square one with the same clearance across the faces and more towards the corners.
    Two walls span the full width in x, two fill the gap between them in y; none overlaps another.
    """
    hx, hy = half
    return [_box_collider([-hx, r, z0], [hx, hy, z1]), _box_collider([-hx, -hy, z0], [hx, -r, z1]),
            _box_collider([r, -r, z0], [hx, r, z1]), _box_collider([-hx, -r, z0], [-r, r, z1])]


def _ray_to_box(angle: float, half: np.ndarray) -> np.ndarray:
    d = np.array([math.cos(angle), math.sin(angle)])
    with np.errstate(divide="ignore"):
        t = np.min(np.where(np.abs(d) > 1e-12, half / np.abs(d), np.inf))
    return t * d


def _angle_in(a: float, a0: float, a1: float) -> bool:
    a = a % (2 * math.pi)
    return a0 < a < a1


def _positive(name: str, **values: float) -> None:
    for key, v in values.items():
        if not (isinstance(v, (int, float)) and v > 0):
            raise ConfigError(f"object '{name}': {key} must be a positive length in metres, got {v!r}")


SHAPES = {"peg": peg, "handle": handle, "base_with_hole": base_with_hole}


def make_object(name: str, shape: str, **params) -> ObjectAsset:
    """The shape's asset; ``density`` (kg/m^3, any shape's parameter) sets its mass, 500 when not given."""
    if shape not in SHAPES:
        raise ConfigError(f"object '{name}': unknown shape '{shape}', available {sorted(SHAPES)}")
    density = params.pop("density", None)
    try:
        asset = SHAPES[shape](name, **params)
    except TypeError as e:
        raise ConfigError(f"object '{name}' ({shape}): {e}") from None
    if density is not None:
        if not isinstance(density, (int, float)) or isinstance(density, bool) or not density > 0:
            raise ConfigError(f"object '{name}': params.density must be a positive number in kg/m^3, got {density!r}")
        asset.density = float(density)
    return asset
