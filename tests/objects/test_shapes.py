import math

import numpy as np
import pytest

from demobot.errors import ConfigError
from demobot.objects import make_object


def test_base_with_hole_is_convex_pieces_of_the_right_volume():
    b = make_object("base", "base_with_hole", size=(0.08, 0.08, 0.05), peg_radius=0.012, clearance=0.001,
                    hole_depth=0.04, sectors=32)
    assert all(p.is_convex for p in b.pieces)
    exact = 0.08 * 0.08 * 0.05 - math.pi * 0.013 ** 2 * 0.04
    assert abs(sum(p.volume for p in b.pieces) - exact) / exact < 2e-3  # chords of 32 sectors
    assert b.keypoints.shape == (8, 3) and not b.axis_symmetric
    # the hole is open: no piece contains a point on the axis above the floor
    probe = np.array([[0.0, 0.0, 0.03]])
    assert not any(p.contains(probe)[0] for p in b.pieces)


def test_peg_keypoints_are_three_points_on_its_axis():
    p = make_object("peg", "peg", radius=0.01, length=0.1)
    assert p.axis_symmetric and np.allclose(p.keypoints[:, :2], 0) and np.allclose(p.keypoints[:, 2], [0, 0.05, 0.1])


@pytest.mark.parametrize("bad, msg", [
    ({"shape": "peg", "radius": -1}, "radius must be a positive length"),
    ({"shape": "base_with_hole", "peg_radius": 0.05}, "leaves no wall"),
    ({"shape": "blob"}, "unknown shape 'blob'"),
    ({"shape": "peg", "colour": 3}, "unexpected keyword"),
    ({"shape": "peg", "density": 0}, "params.density must be a positive number"),
    ({"shape": "peg", "density": "light"}, "params.density must be a positive number"),
])
def test_bad_object_parameters_name_the_object(bad, msg):
    with pytest.raises(ConfigError, match=msg):
        make_object("thing", **bad)


def _inside(prim, pts: np.ndarray) -> np.ndarray:
    """Points inside an axis-aligned box or z-aligned cylinder collider (the shapes here use no rotation)."""
    d = np.abs(pts - np.asarray(prim.pos))
    if prim.kind == "box":
        return np.all(d < np.asarray(prim.size), axis=1)
    r, h = prim.size
    return (np.linalg.norm(d[:, :2], axis=1) < r) & (d[:, 2] < h)


def test_base_colliders_are_boxes_around_an_opening_as_wide_as_the_hole():
    b = make_object("base", "base_with_hole", size=(0.08, 0.08, 0.05), peg_radius=0.012, clearance=0.001,
                    hole_depth=0.04)
    r = b.params["hole_radius"]
    assert {c.kind for c in b.colliders} == {"box"} and len(b.colliders) == 5
    # a circle of the hole's radius, at every depth of the hole, touches no collider
    a = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    for z in np.linspace(0.0105, 0.0495, 5):
        ring = np.c_[0.999 * r * np.cos(a), 0.999 * r * np.sin(a), np.full_like(a, z)]
        assert not any(_inside(c, ring).any() for c in b.colliders)
    # the block outside the hole and the floor under it are solid: grid points land in exactly one box
    g = np.stack(np.meshgrid(*[np.linspace(-0.039, 0.039, 9)] * 2, np.linspace(0.001, 0.049, 7)), -1).reshape(-1, 3)
    in_hole = (np.abs(g[:, :2]).max(axis=1) < r) & (g[:, 2] > 0.01)
    hits = np.sum([_inside(c, g) for c in b.colliders], axis=0)
    assert np.all(hits[~in_hole] == 1) and np.all(hits[in_hole] == 0)


@pytest.mark.parametrize("shape", ["peg", "handle"])
def test_shaft_collider_is_the_visual_cylinder(shape):
    o = make_object("o", shape, radius=0.01, length=0.1)
    shaft = o.colliders[0]
    assert shaft.kind == "cylinder" and np.allclose(shaft.size, [0.01, 0.05]) and np.allclose(shaft.pos, [0, 0, 0.05])
    lo = np.min([np.asarray(c.pos) - np.r_[c.size[0], c.size[0], c.size[1]] if c.kind == "cylinder"
                 else np.asarray(c.pos) - c.size for c in o.colliders], axis=0)
    hi = np.max([np.asarray(c.pos) + np.r_[c.size[0], c.size[0], c.size[1]] if c.kind == "cylinder"
                 else np.asarray(c.pos) + c.size for c in o.colliders], axis=0)
    assert np.allclose(np.c_[lo, hi].T, o.visual.bounds, atol=1e-9)


def test_base_tab_sticks_out_of_the_block_along_y_and_leaves_the_hole_free():
    b = make_object("base", "base_with_hole", size=(0.08, 0.08, 0.05), hole_depth=0.04, tab=[0.05, 0.18, 0.05])
    assert np.allclose(b.visual.bounds, [[-0.04, -0.04, 0.0], [0.04, 0.22, 0.05]])
    # keypoints: the corners of the whole bounding box; the hole (axis) stays at the object frame's origin
    assert np.allclose(b.keypoints.min(0), [-0.04, -0.04, 0.0]) and np.allclose(b.keypoints.max(0), [0.04, 0.22, 0.05])
    assert np.allclose(b.axis[:, :2], 0)
    plain = make_object("base", "base_with_hole", size=(0.08, 0.08, 0.05), hole_depth=0.04)
    assert abs(sum(p.volume for p in b.pieces) - sum(p.volume for p in plain.pieces) - 0.05 * 0.18 * 0.05) < 1e-9
    tab = b.colliders[-1]
    assert len(b.colliders) == 6 and tab.kind == "box"
    assert _inside(tab, np.array([[0.0, 0.13, 0.025]]))[0] and not _inside(tab, np.array([[0.0, 0.0, 0.025]]))[0]
    with pytest.raises(ConfigError, match="tab x size"):
        make_object("base", "base_with_hole", tab=[0.10, 0.1, 0.05])
    with pytest.raises(ConfigError, match=r"tab must be its \[x, y, z\] size"):
        make_object("base", "base_with_hole", tab=[0.05, 0.1])


def test_base_post_stands_on_the_tab_end_and_is_counted_once_in_the_mass():
    b = make_object("base", "base_with_hole", size=(0.08, 0.08, 0.05), hole_depth=0.04,
                    tab=[0.03, 0.10, 0.015], post=[0.03, 0.03, 0.07])
    assert np.allclose(b.visual.bounds, [[-0.04, -0.04, 0.0], [0.04, 0.14, 0.07]])
    assert np.allclose(b.keypoints.max(0), [0.04, 0.14, 0.07])
    plain = make_object("base", "base_with_hole", size=(0.08, 0.08, 0.05), hole_depth=0.04)
    # the bar stops where the post starts: 3 x 7 x 1.5 cm of bar plus 3 x 3 x 7 cm of post
    extra = sum(p.volume for p in b.pieces) - sum(p.volume for p in plain.pieces)
    assert abs(extra - (0.03 * 0.07 * 0.015 + 0.03 * 0.03 * 0.07)) < 1e-9
    # what the left hand holds up by the post (docs/results/sync_grasp_session12/): 197 g, its centre of
    # mass 99 mm from the post's axis (y = 0.125)
    shape = b.visual
    shape.density = b.density
    assert abs(shape.mass - 0.197) < 0.001 and abs((0.125 - shape.center_mass[1]) - 0.099) < 0.001
    bar, post = b.colliders[-2:]
    assert _inside(post, np.array([[0.0, 0.125, 0.06]]))[0] and not _inside(bar, np.array([[0.0, 0.125, 0.06]]))[0]
    assert _inside(bar, np.array([[0.0, 0.08, 0.01]]))[0] and not _inside(post, np.array([[0.0, 0.08, 0.01]]))[0]
    with pytest.raises(ConfigError, match="set tab as well"):
        make_object("base", "base_with_hole", post=[0.03, 0.03, 0.07])
    with pytest.raises(ConfigError, match="leaves nothing of the tab"):
        make_object("base", "base_with_hole", tab=[0.03, 0.03, 0.015], post=[0.03, 0.03, 0.07])
    with pytest.raises(ConfigError, match=r"post must be its \[x, y, z\] size"):
        make_object("base", "base_with_hole", tab=[0.03, 0.1, 0.015], post=[0.03, 0.03])


def test_density_param_sets_the_mass_the_builder_gives_the_body():
    """A lighter sync base is a task parameter (docs/results/sync_grip_session38/: half its mass took the peg's end
    10 mm deeper into the hole), not a scene file edited by hand; the builder's mass is the visual's at this density."""
    sync_base = dict(size=(0.08, 0.08, 0.05), hole_depth=0.04, tab=[0.03, 0.10, 0.015], post=[0.03, 0.03, 0.07])
    default, light = make_object("base", "base_with_hole", **sync_base), make_object("base", "base_with_hole",
                                                                                    density=250, **sync_base)
    masses = []
    for asset in (default, light):
        shape = asset.visual
        shape.density = asset.density  # as scene/builder.py sets the body's inertia
        masses.append(shape.mass)
    assert default.density == 500.0 and light.density == 250.0
    assert abs(masses[0] - 0.197) < 0.001 and abs(masses[1] - masses[0] / 2) < 1e-9
