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
    (dict(shape="peg", radius=-1), "radius must be a positive length"),
    (dict(shape="base_with_hole", peg_radius=0.05), "leaves no wall"),
    (dict(shape="blob"), "unknown shape 'blob'"),
    (dict(shape="peg", colour=3), "unexpected keyword"),
])
def test_bad_object_parameters_name_the_object(bad, msg):
    with pytest.raises(ConfigError, match=msg):
        make_object("thing", **bad)
