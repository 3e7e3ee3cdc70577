import pytest
import torch

from demobot.curricula.pre_grasp import PreGrasp
from demobot.curricula.threshold_anneal import GoalThreshold, ReachRotThreshold, ReachThreshold
from demobot.tasks.spec import STAGE_TYPES


def test_goal_threshold_anneals_to_millimetres_only_on_success():
    c = GoalThreshold(start=0.05, end=0.002, factor=0.5, promote_at=0.8, metric="success_rate")
    c.update({"success_rate": 0.5})
    assert c.thresholds() == {"delta_goal": 0.05}
    for _ in range(10):
        c.update({"success_rate": 0.9})
    assert c.thresholds()["delta_goal"] == pytest.approx(0.002)
    c2 = GoalThreshold()
    c2.load_state_dict(c.state_dict())
    assert c2.delta == pytest.approx(0.002)


def test_pre_grasp_holds_the_hand_open_in_reach_segments_only():
    q = torch.full((2, 5), 0.7)
    stage = torch.tensor([STAGE_TYPES.index("reach"), STAGE_TYPES.index("grasp_and_lift")])
    out = PreGrasp().modify_targets(q, stage, torch.tensor([3, 4]), torch.tensor([0.0, 0.1]))
    assert out[0].tolist() == pytest.approx([0.7, 0.7, 0.7, 0.0, 0.1])
    assert out[1].tolist() == pytest.approx([0.7] * 5)


def test_reach_threshold_anneals_delta_reach_on_reach_success_and_eval_jumps_to_its_end():
    c = ReachThreshold()  # 5 cm -> 1 cm on reach_success_rate >= 0.8
    assert c.thresholds() == {"delta_reach": pytest.approx(0.05)}
    c.update({"goal_success_rate": 1.0, "reach_success_rate": 0.79})  # another stage's success does not count
    assert c.thresholds()["delta_reach"] == pytest.approx(0.05)
    c.update({"reach_success_rate": 0.8})
    assert c.thresholds()["delta_reach"] == pytest.approx(0.04)
    c.finish()
    assert c.thresholds()["delta_reach"] == pytest.approx(0.01)


def test_reach_rot_threshold_anneals_the_palm_orientation_to_env_default():
    c = ReachRotThreshold()  # 0.8 rad -> 0.26 on reach_success_rate >= 0.8
    assert c.thresholds() == {"delta_reach_rot": pytest.approx(0.8)}
    c.update({"reach_success_rate": 0.9, "reach_attempts": 20})
    assert c.thresholds()["delta_reach_rot"] == pytest.approx(0.64)
    c.finish()
    assert c.thresholds()["delta_reach_rot"] == pytest.approx(0.26)


def test_goal_threshold_with_demote_at_loosens_back_to_the_frontier_but_not_past_start():
    c = GoalThreshold(start=0.5, end=0.002, factor=0.8, promote_at=0.8, demote_at=0.2, min_attempts=20)
    c.update({"goal_success_rate": 0.98, "goal_attempts": 251})  # the loose start: nearly all complete
    c.update({"goal_success_rate": 0.9, "goal_attempts": 120})
    assert c.thresholds()["delta_goal"] == pytest.approx(0.32)
    c.update({"goal_success_rate": 0.0, "goal_attempts": 111})  # past the frontier: none complete
    assert c.thresholds()["delta_goal"] == pytest.approx(0.4)
    c.update({"goal_success_rate": 0.5, "goal_attempts": 100})  # between demote_at and promote_at: it stays
    assert c.thresholds()["delta_goal"] == pytest.approx(0.4)
    for _ in range(3):
        c.update({"goal_success_rate": 0.0, "goal_attempts": 100})
    assert c.thresholds()["delta_goal"] == pytest.approx(0.5)  # never looser than its start
    off = GoalThreshold(start=0.5, factor=0.8)  # demote_at off (the report's): a failure never loosens it
    off.update({"goal_success_rate": 0.9, "goal_attempts": 20})
    off.update({"goal_success_rate": 0.0, "goal_attempts": 20})
    assert off.thresholds()["delta_goal"] == pytest.approx(0.4)
    with pytest.raises(ValueError, match="demote_at"):
        GoalThreshold(promote_at=0.8, demote_at=0.8)


def test_threshold_anneal_rejects_a_schedule_that_grows():
    with pytest.raises(ValueError, match="ReachThreshold"):
        ReachThreshold(start=0.01, end=0.05)


def test_threshold_anneal_pools_iterations_until_enough_segments_ended():
    c = ReachThreshold(min_attempts=20)
    c.update({"reach_success_rate": 1.0, "reach_attempts": 1})  # 1 of 1: luck, not yet a decision
    assert c.thresholds()["delta_reach"] == pytest.approx(0.05)
    c.update({"reach_success_rate": 0.0, "reach_attempts": 9})  # pooled 1 of 10
    c.update({"reach_success_rate": 1.0, "reach_attempts": 10})  # pooled 11 of 20 = 0.55 < 0.8: no promotion
    assert c.thresholds()["delta_reach"] == pytest.approx(0.05) and c.pool_n == 0
    c.update({"reach_success_rate": 0.9, "reach_attempts": 20})  # 18 of 20
    assert c.thresholds()["delta_reach"] == pytest.approx(0.04)
    c2 = ReachThreshold()
    c.update({"reach_success_rate": 1.0, "reach_attempts": 5})
    c2.load_state_dict(c.state_dict())  # a resumed run keeps the pool
    assert (c2.delta, c2.pool_n) == (pytest.approx(0.04), 5.0)


def test_threshold_anneal_settles_after_a_change_before_judging_the_new_level():
    # session 30's cycle at 16,384 worlds: fast completions arrive right after a tightening, the timeouts later
    c = GoalThreshold(start=0.0125, end=0.002, factor=0.9, promote_at=0.7, demote_at=0.2, min_attempts=20, settle=3)
    c.update({"goal_success_rate": 0.83, "goal_attempts": 3379})
    assert c.thresholds()["delta_goal"] == pytest.approx(0.01125) and c.wait == 3
    for rate in (0.90, 0.92, 0.89):  # the biased iterations after the change: dropped, no second promotion
        c.update({"goal_success_rate": rate, "goal_attempts": 3000})
    assert c.thresholds()["delta_goal"] == pytest.approx(0.01125) and (c.wait, c.pool_n) == (0, 0.0)
    c.update({"goal_success_rate": 0.5, "goal_attempts": 3000})  # settled: the level's own rate, between the two
    assert c.thresholds()["delta_goal"] == pytest.approx(0.01125)
    c.update({"goal_success_rate": 0.1, "goal_attempts": 3000})  # a demotion starts its own settling
    assert c.thresholds()["delta_goal"] == pytest.approx(0.0125) and c.wait == 3
    c2 = GoalThreshold(settle=3)
    c2.load_state_dict(c.state_dict())  # a resumed run goes on settling
    assert c2.wait == 3
    for _ in range(4):  # three dropped, then a demotion at start: it changes nothing, so no settling
        c.update({"goal_success_rate": 0.0, "goal_attempts": 3000})
    assert c.thresholds()["delta_goal"] == pytest.approx(0.0125) and c.wait == 0
    with pytest.raises(ValueError, match="settle"):
        GoalThreshold(settle=-1)


def test_threshold_anneal_holds_its_level_through_a_warm_starts_lockstep_cohorts():
    # session 32's warm start at 16,384 worlds: the first goal segments to end were 59 drops, then 21,019
    # completions; judged one iteration at a time, the carried 1.13-cm level was demoted three times
    c = GoalThreshold(start=0.0155, end=0.002, factor=0.9, promote_at=0.7, demote_at=0.2, min_attempts=20, settle=11)
    c.load_state_dict({"delta": 0.0113, "pool_ok": 5.0, "pool_n": 10.0, "wait": 0})
    c.hold(4)
    assert (c.wait, c.pool_n) == (4, 0.0)  # what was pooled before the move is not this machine's worlds either
    for rate, n in ((0.0, 59), (0.998, 21019), (0.067, 870), (0.0, 30)):
        c.update({"goal_success_rate": rate, "goal_attempts": n})
    assert c.thresholds()["delta_goal"] == pytest.approx(0.0113) and c.wait == 0
    c.update({"goal_success_rate": 0.0, "goal_attempts": 59})  # held no longer: judged, and demoted
    assert c.thresholds()["delta_goal"] == pytest.approx(0.0113 / 0.9) and c.wait == 11
    c.hold(3)  # a hold shorter than the settling under way does not cut it short
    assert c.wait == 11
    c2 = GoalThreshold(settle=3)
    c2.load_state_dict(c.state_dict())  # a resume inside a hold or a settling longer than its settle goes on with it
    assert c2.wait == 11


def test_threshold_anneal_pools_min_iterations_across_cohorts_before_deciding():
    # session 32 at 0.92 cm: single iterations of 0.72-0.80 among a window pooled at 0.56-0.63
    c = GoalThreshold(start=0.0155, end=0.002, factor=0.9, promote_at=0.7, demote_at=0.2, min_attempts=20,
                      min_iterations=3)
    c.load_state_dict({"delta": 0.0092})
    c.update({"goal_success_rate": 0.80, "goal_attempts": 1000})  # alone it would promote
    c.update({"goal_success_rate": 0.45, "goal_attempts": 1000})
    assert c.thresholds()["delta_goal"] == pytest.approx(0.0092) and c.pool_iters == 2
    c2 = GoalThreshold(min_iterations=3)
    c2.load_state_dict(c.state_dict())  # a resumed run keeps the iterations pooled
    assert c2.pool_iters == 2
    c.update({"goal_success_rate": 0.55, "goal_attempts": 1000})  # pooled 0.60 over three: held, pool emptied
    assert c.thresholds()["delta_goal"] == pytest.approx(0.0092) and (c.pool_iters, c.pool_n) == (0, 0.0)
    for _ in range(3):
        c.update({"goal_success_rate": 0.75, "goal_attempts": 1000})
    assert c.thresholds()["delta_goal"] == pytest.approx(0.0092 * 0.9)
    with pytest.raises(ValueError, match="min_iterations"):
        GoalThreshold(min_iterations=0)


def test_threshold_anneal_with_segments_keys_its_threshold_by_segment_and_reads_only_their_rate():
    """``segments=[reach_handle]``: the threshold is ``delta_reach@reach_handle`` and is judged on that segment's
    own completions, pooled by attempts (async's base reach at 100 % does not promote the handle's)."""
    c = ReachThreshold(segments=["reach_handle"], min_attempts=20)
    assert c.thresholds() == {"delta_reach@reach_handle": pytest.approx(0.05)}
    c.update({"reach_success_rate": 1.0, "reach_attempts": 500,
              "segment/reach_handle_success_rate": 0.5, "segment/reach_handle_attempts": 40})
    assert c.thresholds()["delta_reach@reach_handle"] == pytest.approx(0.05)
    c.update({"segment/reach_handle_success_rate": 0.9, "segment/reach_handle_attempts": 30})
    assert c.thresholds()["delta_reach@reach_handle"] == pytest.approx(0.04)
    two = ReachThreshold(segments=["a", "b"], min_attempts=20)  # pooled: (0.5 * 10 + 1.0 * 30) / 40 = 0.875
    two.update({"segment/a_success_rate": 0.5, "segment/a_attempts": 10,
                "segment/b_success_rate": 1.0, "segment/b_attempts": 30})
    assert two.thresholds() == {"delta_reach@a": pytest.approx(0.04), "delta_reach@b": pytest.approx(0.04)}
    c.finish()
    assert c.thresholds()["delta_reach@reach_handle"] == pytest.approx(0.01)
    for bad in ("reach_handle", []):
        with pytest.raises(ValueError, match="segments"):
            ReachThreshold(segments=bad)


def test_insert_threshold_config_anneals_delta_goal_in_the_insert_alone(builtin):
    """conf/curriculum/insert_threshold.yaml beside goal_threshold: the insert's delta_goal starts at 5 cm and is
    judged on the insert's own completions; the carry's 0.98 does not move it, the other goal segments keep
    goal_threshold's; per_world_thresholds gives the insert's worlds its value."""
    from demobot.curricula.registry import CURRICULUM
    from demobot.envs.subgoals import per_world_thresholds
    from omegaconf import OmegaConf
    from tests.conftest import compose_config

    cfg = compose_config("+task=single_one_step", "+curriculum=[goal_threshold,insert_threshold]")
    cur = {k: CURRICULUM.build(OmegaConf.to_container(v, resolve=True)) for k, v in cfg.curriculum.items()}
    ins = cur["insert_threshold"]
    assert ins.thresholds() == {"delta_goal@insert": pytest.approx(0.05)}
    assert cur["goal_threshold"].thresholds() == {"delta_goal": pytest.approx(0.15)}
    stats = {"goal_success_rate": 0.64, "goal_attempts": 1800, "segment/carry_success_rate": 0.98,
             "segment/carry_attempts": 600, "segment/insert_success_rate": 0.0, "segment/insert_attempts": 600}
    for _ in range(11):  # min_iterations: the insert at 0 of 600 demotes, but 5 cm is its start already
        ins.update(stats)
    assert ins.thresholds()["delta_goal@insert"] == pytest.approx(0.05)
    for _ in range(11):  # the peg on the mouth meets 5 cm: the insert promotes on its own rate
        ins.update({**stats, "segment/insert_success_rate": 0.9})
    assert ins.thresholds()["delta_goal@insert"] == pytest.approx(0.04)
    labels = ["reach", "lift", "carry", "align", "insert"]
    th = per_world_thresholds({"delta_goal": 0.0082, **ins.thresholds()}, torch.tensor([2, 4]), labels)
    assert th["delta_goal"].tolist() == pytest.approx([0.0082, 0.04])


def test_a_threshold_per_goal_segment_keeps_the_aligns_failures_from_being_pooled_with_the_carrys(builtin):
    """goal_threshold on the carry alone beside align_threshold and insert_threshold (single_one_step): the align at
    0.9 tightens its own threshold (2 -> 1.6 cm), then at 0 of 130 loosens it back, while the carry's 0.98 keeps
    tightening the carry's; per_world_thresholds gives each goal segment's worlds its own value."""
    from demobot.curricula.registry import CURRICULUM
    from demobot.envs.subgoals import per_world_thresholds
    from omegaconf import OmegaConf
    from tests.conftest import compose_config

    cfg = compose_config("+task=single_one_step", "+curriculum=[goal_threshold,align_threshold,insert_threshold]",
                         "curriculum.goal_threshold.segments=[carry]", "curriculum.goal_threshold.start=0.00422",
                         "curriculum.goal_threshold.promote_at=0.7")
    cur = {k: CURRICULUM.build(OmegaConf.to_container(v, resolve=True)) for k, v in cfg.curriculum.items()}
    stats = {"goal_success_rate": 0.5, "goal_attempts": 260, "segment/carry_success_rate": 0.98,
             "segment/carry_attempts": 130, "segment/align_success_rate": 0.0, "segment/align_attempts": 130}
    for _ in range(11):  # min_iterations; goal_threshold (its file's settle 0, min_iterations 1) decides every one
        for c in cur.values():
            c.update({**stats, "segment/align_success_rate": 0.9})
    assert cur["align_threshold"].thresholds() == {"delta_goal@align": pytest.approx(0.016)}
    for _ in range(22):  # settle 11, then min_iterations 11
        for c in cur.values():
            c.update(stats)
    assert cur["align_threshold"].thresholds() == {"delta_goal@align": pytest.approx(0.02)}  # loosened by 1/0.8
    assert cur["goal_threshold"].thresholds()["delta_goal@carry"] < 0.00422  # the carry's own rate tightened it
    labels = ["reach", "lift", "carry", "align", "insert"]
    th = {"delta_goal": 0.02}
    for c in cur.values():
        th.update(c.thresholds())
    out = per_world_thresholds(th, torch.tensor([2, 3, 4]), labels)
    assert out["delta_goal"].tolist() == pytest.approx([th["delta_goal@carry"], 0.02, 0.05])
