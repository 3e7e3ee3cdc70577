"""The synthetic demo: rendered frames agree with the ground truth it writes."""
import numpy as np
import pytest

from demobot.demo.synthetic.generate import project


def test_keyframes_follow_the_task_segments(sync_demo, sync_task):
    assert [k.label for k in sync_demo.keyframes] == [s.label for s in sync_task.segments]
    assert sync_demo.source == "synthetic" and sync_demo.num_frames == sync_demo.keyframes[-1].frame + 4


def test_depth_agrees_with_the_ground_truth_object_poses(sync_demo):
    gt = sync_demo.ground_truth()
    K, T_wc = sync_demo.camera.K, sync_demo.camera.T_world_cam
    for f in (0, sync_demo.num_frames - 1):
        depth = sync_demo.depth(f)
        for name in ("peg", "base"):
            T = gt[f"object_{name}"][f]
            top = T[:3, :3] @ np.array([0, 0, 0.03]) + T[:3, 3]  # a point inside the lower part of the object
            uv, z = project(K, T_wc, top)
            u, v = np.round(uv).astype(int)
            # the surface seen at that pixel lies within the object's radius in front of the point
            assert 0 < z - depth[v, u] < 0.045, (name, f, z, depth[v, u])


def test_hand_joints_project_onto_skin_coloured_pixels(sync_demo):
    gt = sync_demo.ground_truth()
    f = 0  # both hands open in the air
    rgb = sync_demo.rgb(f).astype(int)
    for side in ("left", "right"):
        uv = np.round(gt[f"{side}_joints2d"][f]).astype(int)
        vis = gt[f"{side}_visible"][f]
        assert vis.sum() >= 15
        colours = rgb[uv[vis, 1], uv[vis, 0]]
        skin = (colours[:, 0] > colours[:, 2] + 30) & (colours[:, 0] > 120)
        assert skin.mean() > 0.8, colours


def test_held_objects_move_with_their_hand(sync_demo):
    gt = sync_demo.ground_truth()
    lift = [k.frame for k in sync_demo.keyframes if k.label == "lift"][0]
    end = sync_demo.num_frames - 1
    for side, obj in (("right", "peg"), ("left", "base")):
        def rel(f):
            wrist = np.eye(4)
            wrist[:3, :3], wrist[:3, 3] = gt[f"{side}_R"][f], gt[f"{side}_t"][f]
            return np.linalg.inv(wrist) @ gt[f"object_{obj}"][f]
        assert np.abs(rel(lift) - rel(end)).max() < 1e-9
    assert gt["object_peg"][end][2, 3] > gt["object_peg"][0][2, 3] + 0.2  # lifted into the air


@pytest.mark.parametrize("task_name", ["sync", "async", "single_one_step", "single_multi_step"])
def test_every_task_has_a_demo_script_that_reaches_its_goals(task_name, builtin):
    from demobot.demo.synthetic.motion import DemoScript, build_motion
    from demobot.hands.mano import OpenSkeleton
    from demobot.objects import make_object
    from demobot.tasks.registry import TASK
    from tests.conftest import task_config

    task = TASK.build(task_config(task_name))
    cfg = {k: v for k, v in task.demo.items() if k != "camera"}
    assets = {o.name: make_object(o.name, o.shape, **o.params) for o in task.objects}
    sides = sorted({r.hand.replace("allegro_", "") for r in task.robots})
    m = build_motion(task, assets, DemoScript(**cfg), {s: OpenSkeleton(s) for s in sides})
    assert [k.label for k in m["keyframes"]] == [s.label for s in task.segments]
    last = m["keyframes"][-1].frame
    goal = task.demo["goals"]["insert"]
    moved = next(n for n, g in goal.items() if 'relative_to' in g)
    rel = np.linalg.inv(m["objects"][goal[moved]["relative_to"]][last]) @ m["objects"][moved][last]
    assert np.allclose(rel[:3, 3], goal[moved]["pos"], atol=1e-9)  # inserted at the demo's last keyframe


def test_the_hand_closes_on_the_part_it_holds():
    """The grasp width and palm clearance come from the pieces near the grasp point: the tab, not the block."""
    import numpy as np

    from demobot.demo.synthetic.motion import _held_vertices
    from demobot.objects import make_object

    tabbed = make_object("base", "base_with_hole", tab=[0.05, 0.18, 0.05])
    held = _held_vertices(tabbed, np.array([0.0, 0.16, 0.04]))
    assert np.isclose(np.ptp(held[:, 0]), 0.05) and held[:, 1].min() >= 0.04 - 1e-9
    plain = make_object("base", "base_with_hole")
    assert len(_held_vertices(plain, np.array([0.0, 0.0, 0.04]))) == len(plain.visual.vertices)


def test_a_grasp_whose_thumb_axis_runs_along_the_held_part_is_flagged(caplog):
    import logging

    import numpy as np

    from demobot.demo.synthetic.motion import _check_straddle, _frame_from, _held_vertices
    from demobot.objects import make_object

    tabbed = make_object("base", "base_with_hole", tab=[0.05, 0.18, 0.05])
    held = _held_vertices(tabbed, np.array([0.0, 0.16, 0.04]))
    along_x = _frame_from([0.87, 0, -0.5], [-0.5, 0, -0.87])  # thumb axis along the tab's 18 cm
    along_y = _frame_from([0, -1, 0], [0, 0, -1])  # fingers along the tab: thumb axis across its 5 cm
    with caplog.at_level(logging.WARNING):
        assert not _check_straddle("base", held, along_x, 0.05)
        assert _check_straddle("base", held, along_y, 0.05)
    assert "thumb and fingers will not oppose" in caplog.text


def test_the_straddle_check_looks_at_what_the_fingers_close_on_not_the_bar_under_it():
    """The sync base's post (3 cm across) on a 10-cm bar, held level from above: the thumb axis crosses
    the post's 3 cm; the bar is near the grasp point but 4 cm below where the fingers close."""
    import numpy as np

    from demobot.demo.synthetic.motion import _check_straddle, _frame_from, _held_vertices, _pinched_vertices
    from demobot.objects import make_object

    post = make_object("base", "base_with_hole", tab=[0.03, 0.10, 0.015], post=[0.03, 0.03, 0.07])
    point, level = np.array([0.0, 0.125, 0.055]), _frame_from([1, 0, 0], [0, 0, -1])
    assert np.isclose(np.ptp(_held_vertices(post, point)[:, 1]), 0.10)  # bar and post
    pinched = _pinched_vertices(post, point, level)
    assert np.isclose(np.ptp(pinched[:, 1]), 0.03) and pinched[:, 2].min() == 0.0  # the post alone, to the table
    assert _check_straddle("base", pinched, level, 0.03)


def test_the_palm_clears_the_part_under_it_not_its_far_end():
    """A pitched grasp of a long bar along the fingers: the palm ends ``gap`` above the bar beneath it; the
    bar's far end behind the wrist, which the whole-part rule cleared, no longer lifts the hand (it lifted
    async's base grasp 1.8 cm and put the thumb on the block's top: docs/results/learning_log.md)."""
    import numpy as np
    import trimesh

    from demobot.demo.synthetic.motion import _frame_from, _palm_lift

    bar = trimesh.creation.box([0.05, 0.40, 0.05])  # centred at 0: top face at z = 0.025, ends at y = +-0.2
    surface = trimesh.sample.sample_surface_even(bar, 20000, seed=0)[0]
    R = _frame_from([0, -0.87, -0.5], [0, -0.5, -0.87])  # fingers along -y, pitched 30 deg down
    palm = np.array([0.0, 0.0, 0.02])  # 5 mm inside the top face
    lift = _palm_lift(surface, palm, R, gap=0.015)
    back = R[:, 2]
    under = surface[np.abs((surface - palm) @ R[:, 0]) <= 0.06]
    assert np.isclose(np.max((under - (palm + back * lift)) @ back), -0.015, atol=2e-3)  # gap above the part under it
    whole_part = np.max(surface @ back) + 0.015 - palm @ back  # the old rule: the bar's far top edge
    assert whole_part > lift + 0.05
    assert _palm_lift(surface, palm + back * 0.1, R, gap=0.015) == 0.0  # already clear: not moved


@pytest.mark.parametrize("mark", ["grasped", "pre_grasp"])
def test_the_reach_keyframe_marks_the_closed_grasp_or_the_pre_grasp_pose(mark, builtin):
    """grasped: the hand has closed and stays closed, the object has not moved yet (the peg is lifted only in
    the next segment); pre_grasp: the hand is still open, back off along its palm normal."""
    from demobot.demo.synthetic.motion import DemoScript, build_motion
    from demobot.hands.mano import OpenSkeleton
    from demobot.objects import make_object
    from demobot.tasks.registry import TASK
    from tests.conftest import task_config

    task = TASK.build(task_config("single_one_step"))
    cfg = {k: v for k, v in task.demo.items() if k != "camera"}
    assets = {o.name: make_object(o.name, o.shape, **o.params) for o in task.objects}
    m = build_motion(task, assets, DemoScript(**cfg, reach_keyframe=mark), {"right": OpenSkeleton("right")})
    reach, lift = m["keyframes"][0].frame, m["keyframes"][1].frame
    closure, peg = m["hands"]["right"]["closure"], m["objects"]["peg"]
    assert np.allclose(peg[reach], peg[0])  # not moved before the reach keyframe
    if mark == "grasped":
        assert closure[reach] == pytest.approx(closure.max()) and closure[reach - 10] < closure[reach] - 0.1
        assert peg[lift][2, 3] > peg[0][2, 3] + 0.05
    else:
        assert closure[reach] == pytest.approx(0.0) and reach == 75  # start 0.5 s + reach 2.0 s at 30 fps


def test_an_unknown_reach_keyframe_is_a_config_error():
    from demobot.demo.synthetic.motion import DemoScript
    from demobot.errors import ConfigError

    with pytest.raises(ConfigError, match="demo.reach_keyframe"):
        DemoScript(reach_keyframe="touch")
