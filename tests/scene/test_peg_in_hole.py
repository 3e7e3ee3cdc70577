"""The objects' primitive colliders keep the task possible: a peg dropped over the hole goes in.

A peg of the task's radius must slide down to the hole's floor; one wider than the hole must stay on
the mouth (the negative control: a hole that swallowed everything would pass the first check too).
"""
import mujoco
import numpy as np
import pytest

from demobot.scene.builder import build_scene
from demobot.scene.spec import SceneConfig

HOLE = {"size": [0.08, 0.08, 0.05], "peg_radius": 0.012, "clearance": 0.001, "hole_depth": 0.04}


STIFF = {"object_solref": [0.01, 1.0], "object_solimp": [0.95, 0.99, 0.001]}


def _scene(peg_radius: float, physics: dict | None = None):
    return build_scene(SceneConfig.from_dict({
        "robots": [{"name": "arm", "arm": "ur3", "hand": "allegro_right"}],
        "objects": [{"name": "base", "shape": "base_with_hole", "pos": [0.45, 0.6], "params": HOLE},
                    {"name": "peg", "shape": "peg", "pos": [0.45, 0.3], "params": {"radius": peg_radius, "length": 0.1}}],
        "visual": False, "physics": physics or {},
    }))


def _drop_peg_over_hole(scene, offset=(0.0005, -0.0003), height=0.01, seconds=1.0):
    """Rest the base, then release the upright peg ``height`` above the hole's mouth; return its final pose."""
    m, d = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    for _ in range(50):
        mujoco.mj_step(m, d)
    base, peg = scene.info.object("base"), scene.info.object("peg")
    mouth = d.xpos[base.body][2] + HOLE["size"][2]
    q = d.qpos[peg.qpos_adr:peg.qpos_adr + 7]
    q[:3] = [d.xpos[base.body][0] + offset[0], d.xpos[base.body][1] + offset[1], mouth + height]
    q[3:] = [1, 0, 0, 0]
    d.qvel[peg.dof_adr:peg.dof_adr + 6] = 0
    for _ in range(int(seconds / m.opt.timestep)):
        mujoco.mj_step(m, d)
    return d.xpos[peg.body].copy(), d.xmat[peg.body].reshape(3, 3)[:, 2].copy(), mouth, d.xpos[base.body].copy()


def test_a_peg_of_the_task_radius_drops_to_the_floor_of_the_hole():
    pos, axis, mouth, base = _drop_peg_over_hole(_scene(HOLE["peg_radius"]))
    floor = mouth - HOLE["hole_depth"]
    assert pos[2] < mouth - 0.03  # deep in the hole, not resting on the mouth
    assert abs(pos[2] - floor) < 2e-3, (pos[2], floor)  # on the floor of the hole
    assert np.linalg.norm(pos[:2] - base[:2]) < HOLE["clearance"] * np.sqrt(2) + 1e-4  # held by the walls
    assert axis[2] > 0.99  # upright


# 3 mm wider than the hole: with 1 mm of overlap MuJoCo's soft contacts let a peg wedge about 3 mm into
# the mouth (measured), which says nothing about the hole.
@pytest.mark.parametrize("radius", [0.016])
def test_a_peg_wider_than_the_hole_stays_on_the_mouth(radius):
    pos, _, mouth, _ = _drop_peg_over_hole(_scene(radius))
    assert pos[2] > mouth - 2e-3


def _deepest_under_press(scene, newtons: float) -> float:
    """The peg dropped into the hole, then pressed onto its floor with ``newtons`` for 1 s: its deepest
    penetration into the base (m)."""
    m, d = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    base, peg = scene.info.object("base"), scene.info.object("peg")
    for _ in range(50):
        mujoco.mj_step(m, d)
    q = d.qpos[peg.qpos_adr:peg.qpos_adr + 7]
    q[:3] = [d.xpos[base.body][0], d.xpos[base.body][1], d.xpos[base.body][2] + HOLE["size"][2] + 0.01]
    q[3:] = [1, 0, 0, 0]
    for _ in range(int(1.0 / m.opt.timestep)):
        mujoco.mj_step(m, d)
    d.xfrc_applied[peg.body] = [0, 0, -newtons, 0, 0, 0]
    for _ in range(int(1.0 / m.opt.timestep)):
        mujoco.mj_step(m, d)
    pair = {base.body, peg.body}
    dist = [d.contact[i].dist for i in range(d.ncon)
            if {m.geom_bodyid[d.contact[i].geom1], m.geom_bodyid[d.contact[i].geom2]} == pair]
    assert dist, "the peg does not touch the base"
    return -min(dist)


def test_default_contacts_let_a_light_peg_sink_millimetres_and_stiff_ones_do_not():
    """MuJoCo's contact is a spring in acceleration units, so the 22-g peg gives way in proportion to the
    force: 20 N (what a hand's grip and an arm's push reach) sinks it ~6 mm into the hole's floor under
    MuJoCo's defaults, more than a hole's 1 mm of clearance; physics.object_solref/solimp as STIFF ~0.7."""
    soft = _deepest_under_press(_scene(HOLE["peg_radius"]), 20.0)
    stiff = _deepest_under_press(_scene(HOLE["peg_radius"], STIFF), 20.0)
    assert soft > 4e-3, soft
    assert stiff < 1e-3, stiff
    assert 1e-4 < stiff  # still a soft contact, not a failure to touch


def test_a_peg_drops_into_the_hole_with_stiff_contacts_too():
    pos, axis, mouth, _ = _drop_peg_over_hole(_scene(HOLE["peg_radius"], STIFF))
    assert abs(pos[2] - (mouth - HOLE["hole_depth"])) < 2e-3 and axis[2] > 0.99
