import math

import pytest
import torch

from demobot.rewards.base import RewardContext, RewardManager
from demobot.rewards.registry import REWARD_TERM
from demobot.tasks.spec import STAGE_TYPES


@pytest.fixture
def ctx():
    """Two worlds: palm 0.3 m from the object's centre; fingertips 0.05 m off its surface."""
    surface = torch.tensor([[[0.0, 0.0, 0.0], [0.0, 0.0, 0.1]]]).expand(2, -1, -1)
    kps = torch.tensor([[[0.0, 0.0, 0.0], [0.0, 0.0, 0.1]]]).expand(2, -1, -1)
    return RewardContext(
        hand_pos=torch.tensor([[0.3, 0.0, 0.05], [0.0, 0.0, 0.05]]),
        fingertips=torch.tensor([[[0.05, 0.0, 0.0], [0.05, 0.0, 0.1]]]).expand(2, -1, -1),
        object_com=torch.tensor([[0.0, 0.0, 0.05]] * 2), object_surface=surface, object_keypoints=kps,
        goal_keypoints=kps + torch.tensor([0.1, 0.0, 0.0]), object_height=torch.tensor([0.01, 0.2]),
        stage=torch.tensor([STAGE_TYPES.index("reach"), STAGE_TYPES.index("goal")]),
        events={"sync": torch.tensor([False, True])}, thresholds={})


def build(name, **kw):
    return REWARD_TERM.build({"name": name, **kw})


def test_dense_terms_match_table_2(ctx, builtin):
    assert torch.allclose(build("reach").value(ctx), torch.tensor([1 - math.tanh(1.0), 1.0]))
    assert torch.allclose(build("grasp").value(ctx), torch.tensor([1 - math.tanh(1.0)] * 2))
    assert torch.allclose(build("goal").value(ctx), torch.tensor([1 - math.tanh(1.0)] * 2))


def test_reach_measures_the_palm_to_its_reach_target_when_given(ctx, builtin):
    # world 0's palm sits on its target, world 1's is 0.3 m from it: the object's centre no longer counts
    ctx.reach_target = torch.tensor([[0.3, 0.0, 0.05], [0.3, 0.0, 0.05]])
    assert torch.allclose(build("reach").value(ctx), torch.tensor([1.0, 1 - math.tanh(1.0)]))
    assert build("reach_bonus", threshold=0.05).value(ctx).tolist() == [1.0, 0.0]


def test_bonuses_fire_on_their_thresholds(ctx, builtin):
    assert build("reach_bonus", threshold=0.05).value(ctx).tolist() == [0.0, 1.0]
    assert build("lift_bonus", threshold=0.05).value(ctx).tolist() == [0.0, 1.0]
    assert build("goal_bonus", threshold=0.2).value(ctx).tolist() == [1.0, 1.0]
    ctx.thresholds["delta_goal"] = 0.05  # the curriculum's threshold wins over the configured one
    assert build("goal_bonus", threshold=0.2).value(ctx).tolist() == [0.0, 0.0]
    assert build("sync_bonus").value(ctx).tolist() == [0.0, 1.0]


def test_scale_and_stage_gating(ctx, builtin):
    goal = build("goal", scale=15.0, stages=["goal"])
    assert torch.allclose(goal(ctx), torch.tensor([0.0, 15 * (1 - math.tanh(1.0))]))
    total, parts = RewardManager({"goal": goal, "reach": build("reach", scale=1.0)})(ctx)
    assert torch.allclose(total, parts["goal"] + parts["reach"])
    with pytest.raises(Exception, match="unknown stages"):
        build("reach", stages=["flying"])


def test_goal_coarse_is_the_goal_term_with_a_slope_far_from_the_goal(ctx, builtin):
    """conf/reward_term/goal_coarse.yaml composes beside the report's goal term; 45 cm off, table 2's std 0.1 gives
    ~3e-4, the coarse term's 0.4 gives 1 - tanh(1.125) = 0.19 (x5 in the goal stage only)."""
    from hydra import compose, initialize_config_dir

    from demobot.app import CONF_DIR

    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["+task=sync", "+reward_term=goal_coarse"])
    assert {"goal", "goal_coarse"} <= set(cfg.reward_term)
    coarse, goal = REWARD_TERM.build(cfg.reward_term.goal_coarse), REWARD_TERM.build(cfg.reward_term.goal)
    ctx.goal_keypoints = ctx.object_keypoints + torch.tensor([0.45, 0.0, 0.0])
    assert torch.allclose(coarse(ctx), torch.tensor([0.0, 5 * (1 - math.tanh(0.45 / 0.4))]))
    assert float(goal(ctx)[1]) < 15 * 3e-4 < float(coarse(ctx)[1]) / 100


def test_goal_fine_has_the_slope_at_millimetres(ctx, builtin):
    """conf/reward_term/goal_fine.yaml: from 1 cm to 2 mm off its goal the fine term (std 0.01, x5) rises
    5 * (tanh(1) - tanh(0.2)) = 2.82, table 2's term (std 0.1, x15) 15 * (tanh(0.1) - tanh(0.02)) = 1.20."""
    from hydra import compose, initialize_config_dir

    from demobot.app import CONF_DIR

    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["+task=sync", "+reward_term=[goal_coarse,goal_fine]"])
    assert {"goal", "goal_coarse", "goal_fine"} <= set(cfg.reward_term)
    fine, goal = REWARD_TERM.build(cfg.reward_term.goal_fine), REWARD_TERM.build(cfg.reward_term.goal)

    def at(d):  # world 1 (goal stage) with its keypoints d metres off their goal
        ctx.goal_keypoints = ctx.object_keypoints + torch.tensor([d, 0.0, 0.0])
        return float(fine(ctx)[1]), float(goal(ctx)[1])

    (f10, g10), (f2, g2) = at(0.01), at(0.002)
    assert f2 - f10 == pytest.approx(5 * (math.tanh(1.0) - math.tanh(0.2)), rel=1e-4)
    assert g2 - g10 == pytest.approx(15 * (math.tanh(0.1) - math.tanh(0.02)), rel=1e-4)
    assert float(fine(ctx)[0]) == 0.0  # world 0 is in its reach stage: the term is gated to the goal stage


def test_bonuses_pay_only_on_the_completing_step(ctx, builtin):
    ctx.events["segment_success"] = torch.tensor([True, False])  # world 1 is inside the threshold, not done
    assert build("goal_bonus", threshold=0.2).value(ctx).tolist() == [1.0, 0.0]
    assert build("reach_bonus", threshold=0.5).value(ctx).tolist() == [1.0, 0.0]
    assert build("switch_bonus").value(ctx).tolist() == [0.0, 0.0]  # no switch event in this task


def _rot_z(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return torch.tensor([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_goal_relative_scores_the_peg_in_the_holes_frame(ctx, builtin):
    """A hole frame (three corners) and a peg on its axis at the sub-goal. Moving and turning both parts together
    leaves goal_relative at its top while the goal term falls; the peg 5.5 mm off the hole's axis (sync's 9,182 at
    the end of its pre-insert, docs/results/gpu_session32/insert.py) scores 1 - tanh(0.55); a pair without a
    partner scores 0."""
    hole = torch.tensor([[-0.04, -0.04, 0.0], [0.04, -0.04, 0.0], [-0.04, 0.04, 0.0]])
    peg = torch.tensor([[0.0, 0.0, 0.07], [0.0, 0.0, 0.12], [0.0, 0.0, 0.17]])
    move = lambda p, deg, t: p @ _rot_z(deg).T + torch.tensor(t)  # noqa: E731
    ctx.goal_keypoints, ctx.partner_goal_frame = peg.expand(2, -1, -1), hole.expand(2, -1, -1)
    # world 0: both parts 3 cm off and turned 30 degrees together; world 1: the peg 5.5 mm off the axis
    ctx.object_keypoints = torch.stack([move(peg, 30, [0.03, 0.0, 0.0]), peg + torch.tensor([0.0055, 0.0, 0.0])])
    ctx.partner_frame = torch.stack([move(hole, 30, [0.03, 0.0, 0.0]), hole])
    rel, goal = build("goal_relative", std=0.01), build("goal", std=0.1)
    assert torch.allclose(rel.value(ctx), torch.tensor([1.0, 1 - math.tanh(0.55)]), atol=1e-5)
    assert float(goal.value(ctx)[0]) < 0.75  # the absolute term sees the pair's 3-cm move
    ctx.partner_frame = ctx.partner_goal_frame = None
    assert rel.value(ctx).tolist() == [0.0, 0.0]
    with pytest.raises(ValueError, match="std"):
        build("goal_relative", std=0.0)


def test_goal_relative_lateral_scores_the_offset_across_the_pegs_axis_of_the_chosen_keypoints(ctx, builtin):
    """The peg 4 cm above its sub-goal along its axis and 3 mm across it (coming down on the hole): the full
    relative distance saturates the tanh, the lateral one reads the 3 mm. Tilted about its lower end, only the
    keypoints above it move across: ``keypoints=[0]`` (the lower end) reads 0."""
    hole = torch.tensor([[-0.04, -0.04, 0.0], [0.04, -0.04, 0.0], [-0.04, 0.04, 0.0]]).expand(2, -1, -1)
    peg = torch.tensor([[0.0, 0.0, 0.01], [0.0, 0.0, 0.06], [0.0, 0.0, 0.11]])
    ctx.goal_keypoints, ctx.partner_frame, ctx.partner_goal_frame = peg.expand(2, -1, -1), hole, hole
    tilt = torch.tensor([[0.0, 0.0, 0.0], [0.05 * math.sin(0.2), 0.0, 0.05 * (math.cos(0.2) - 1)],
                         [0.10 * math.sin(0.2), 0.0, 0.10 * (math.cos(0.2) - 1)]])
    ctx.object_keypoints = torch.stack([peg + torch.tensor([0.003, 0.0, 0.04]), peg + tilt])
    full, lateral = build("goal_relative", std=0.01), build("goal_relative", std=0.01, lateral=True)
    end = build("goal_relative", std=0.01, lateral=True, keypoints=[0])
    assert float(full.value(ctx)[0]) < 0.01
    assert float(lateral.value(ctx)[0]) == pytest.approx(1 - math.tanh(0.3), abs=1e-5)
    mean_across = (0.05 + 0.10) * math.sin(0.2) / 3  # the three keypoints' offsets across the axis, averaged
    assert float(lateral.value(ctx)[1]) == pytest.approx(1 - math.tanh(mean_across / 0.01), abs=1e-5)
    assert float(end.value(ctx)[1]) == pytest.approx(1.0, abs=1e-6)
    with pytest.raises(ValueError, match="keypoints"):
        build("goal_relative", keypoints=[])


def test_goal_axis_config_scores_the_pegs_tilt_with_its_end_centred(ctx, builtin):
    """conf/reward_term/goal_axis.yaml: goal_relative on the peg's upper keypoint. Sync's 10-cm peg with its lower
    end on the hole's axis, tilted 22.7 deg about it (9,567's median at its closest step, docs/results/gpu_session35/),
    scores 1 - tanh(0.1 sin(22.7 deg) / 0.03), 0.14; upright it scores 1; the end term reads 1 in both."""
    from pathlib import Path

    import yaml
    cfg = yaml.safe_load((Path(__file__).parents[2] / "conf/reward_term/goal_axis.yaml").read_text())["goal_axis"]
    axis, end = REWARD_TERM.build(cfg), build("goal_relative", std=0.01, lateral=True, keypoints=[0])
    assert axis.scale == 5.0 and axis.stages == ("goal",)
    hole = torch.tensor([[-0.04, -0.04, 0.0], [0.04, -0.04, 0.0], [-0.04, 0.04, 0.0]]).expand(2, -1, -1)
    peg = torch.tensor([[0.0, 0.0, 0.01], [0.0, 0.0, 0.06], [0.0, 0.0, 0.11]])
    ctx.goal_keypoints, ctx.partner_frame, ctx.partner_goal_frame = peg.expand(2, -1, -1), hole, hole
    a = math.radians(22.7)
    tilt = torch.tensor([[0.0, 0.0, 0.0], [0.05 * math.sin(a), 0.0, 0.05 * (math.cos(a) - 1)],
                         [0.10 * math.sin(a), 0.0, 0.10 * (math.cos(a) - 1)]])
    ctx.object_keypoints = torch.stack([peg + torch.tensor([0.0, 0.0, 0.02]), peg + tilt])  # upright 2 cm up; tilted
    expected = 1 - math.tanh(0.10 * math.sin(a) / 0.03)
    assert axis.value(ctx).tolist() == pytest.approx([1.0, expected], abs=1e-5)
    assert 0.13 < expected < 0.15
    assert end.value(ctx).tolist() == pytest.approx([1.0, 1.0], abs=1e-5)


def test_goal_depth_config_pays_the_depth_in_the_hole_not_the_hole_lowered_to_the_peg(ctx, builtin):
    """conf/reward_term/goal_depth.yaml: goal_relative's full offset of the peg's lower end, std 3 cm. World 0: the
    peg 2 cm short of its sub-goal in the hole, the hole at its goal; world 1: the peg at its own goal in the world
    and the hole 2 cm below its goal (sync's 10,504 lowers the base ~2 cm under a peg stuck ~1.5 cm short,
    docs/results/gpu_session37/). Both read 1 - tanh(2/3), 0.42, where the peg's absolute goal term reads 1 in
    world 1; at the sub-goal it reads 1."""
    from pathlib import Path

    import yaml
    cfg = yaml.safe_load((Path(__file__).parents[2] / "conf/reward_term/goal_depth.yaml").read_text())["goal_depth"]
    depth = REWARD_TERM.build(cfg)
    assert depth.scale == 5.0 and depth.stages == ("goal",)
    hole = torch.tensor([[-0.04, -0.04, 0.0], [0.04, -0.04, 0.0], [-0.04, 0.04, 0.0]])
    peg = torch.tensor([[0.0, 0.0, 0.01], [0.0, 0.0, 0.06], [0.0, 0.0, 0.11]])
    up = torch.tensor([0.0, 0.0, 0.02])
    ctx.goal_keypoints, ctx.partner_goal_frame = peg.expand(2, -1, -1), hole.expand(2, -1, -1)
    ctx.object_keypoints = torch.stack([peg + up, peg])
    ctx.partner_frame = torch.stack([hole, hole - up])
    expected = 1 - math.tanh(0.02 / 0.03)
    assert depth.value(ctx).tolist() == pytest.approx([expected, expected], abs=1e-5)
    assert float(build("goal", std=0.1).value(ctx)[1]) == pytest.approx(1.0, abs=1e-6)
    ctx.object_keypoints, ctx.partner_frame = peg.expand(2, -1, -1), hole.expand(2, -1, -1)
    assert depth.value(ctx).tolist() == pytest.approx([1.0, 1.0], abs=1e-6)


def test_reach_path_scores_the_palm_to_the_demos_palm_now_and_falls_back_to_the_reach_target(ctx, builtin):
    """reach_path (std 0.1): world 0's palm on the path's point, world 1's 0.1 m from it; without a path target
    (no env) it measures to the reach target, as reach does."""
    term = build("reach_path")
    ctx.reach_path_target = torch.tensor([[0.3, 0.0, 0.05], [0.0, 0.1, 0.05]])
    assert torch.allclose(term.value(ctx), torch.tensor([1.0, 1 - math.tanh(1.0)]))
    ctx.reach_path_target = None
    ctx.reach_target = torch.tensor([[0.3, 0.0, 0.05], [0.0, 0.0, 0.15]])
    assert torch.allclose(term.value(ctx), torch.tensor([1.0, 1 - math.tanh(1.0)]))
    assert term.uses_reach_path and not getattr(build("reach"), "uses_reach_path", False)
