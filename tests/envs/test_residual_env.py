"""The residual environment on CPU MuJoCo with the short sync demo's processed artifact."""
import math

import pytest
import torch
from torchrl.envs.utils import check_env_specs

from demobot.envs.build import make_env
from demobot.envs.subgoals import per_world_thresholds
from demobot.pipeline.artifact import ArtifactError
from tests.conftest import compose_config


def env_for(art, *overrides, n=2):
    cfg = compose_config("+task=sync", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0", *overrides)
    return make_env(cfg, n, art)


@pytest.fixture(scope="module")
def env(sync_processed):
    return env_for(sync_processed)


def test_specs_and_observation_layout(env):
    check_env_specs(env)
    assert env.obs_dim == sum(k for _, k in env.obs_layout) == 280  # 46 q, 46 qd, 2 objects, 5 segments, ..., 2 palms and their reach targets
    td = env.reset()
    assert td["observation"].shape == (2, env.obs_dim) and torch.isfinite(td["observation"]).all()


def test_s0_stands_at_the_priors_first_frame(env):
    env.reset()
    q = env.reader.read().q
    assert torch.allclose(q, env.prior.q[0].expand_as(q), atol=1e-5)


def test_residual_is_clipped_to_a_quarter_radian(env):
    env.reset()
    env.seg[:] = 2  # a goal segment: the pre-grasp curriculum leaves the hands alone
    base = env.demo_action()
    target = env.targets(torch.ones(2, env.nu))
    expect = torch.minimum(base + 0.25, env.q_hi)
    assert torch.allclose(target, expect)
    free = env_for(env.prior.source, "ablation=no_clip")
    free.reset()
    free.seg[:] = 2
    assert torch.allclose(free.targets(torch.ones(2, free.nu)), torch.minimum(free.demo_action() + 1.0, free.q_hi))


def test_pre_grasp_holds_the_acting_hands_open_while_reaching(env):
    env.reset()  # segment 0 is "reach": both hands act
    target = env.targets(torch.zeros(2, env.nu))
    for dims in env.hand_dims:
        assert torch.allclose(target[:, dims], env.open_pose[dims].expand(2, -1))


def test_no_prior_replaces_the_demo_by_the_home_pose(sync_processed):
    e = env_for(sync_processed, "ablation=no_prior")
    e.reset()
    home = torch.as_tensor(e.sim.info.home_qpos, dtype=torch.float32)[e.reader.qpos_adr]
    assert torch.allclose(e.demo_action(), home.expand(2, -1))
    assert e.cfg.residual_clip is None


def test_no_segment_indexes_the_demo_by_global_time(sync_processed):
    e = env_for(sync_processed, "ablation=no_segment")
    e.reset()
    e.seg[:] = 3
    frame = 10
    e.sim.set("time", torch.full((2,), frame / e.prior.fps, dtype=torch.float64))
    assert torch.allclose(e.demo_action(), e.prior.q[frame].expand(2, -1), atol=1e-5)
    seg_env = env_for(sync_processed)
    seg_env.reset()
    seg_env.seg[:] = 3
    start = int(seg_env.prior.seg_start[3])
    assert torch.allclose(seg_env.demo_action(), seg_env.prior.q[start].expand(2, -1))  # restarts at the segment


def test_reaching_a_sub_goal_advances_pays_the_bonus_and_stores_the_state(sync_processed):
    e = env_for(sync_processed, "env.delta_reach=1.0", "env.delta_reach_rot=4.0", "reset.p_init=0.0")  # every hand is "within reach"
    td = e.reset()
    td["action"] = torch.zeros(2, e.nu)
    out, td = e.step_and_maybe_reset(td)
    assert e.seg.tolist() == [1, 1]
    # r_reach (dense, both pairs) + B_reach 50 per acting hand, paid on the completing step
    stats = e.stats.pop()
    assert stats["reward/reach_bonus"] == pytest.approx(100.0)
    assert stats["reach_success_rate"] == 1.0 and stats["goal_success_rate"] == 0.0  # 2 of 2 reach segments done
    assert out["next", "reward"].min() > 100.0
    assert int(e.c.reset.count[0]) == 2  # both worlds' terminal states of segment 0 are in the buffer


@pytest.mark.parametrize("terminal", [True, False])
def test_timeout_fails_the_episode_and_success_gated_reset_resumes_from_the_stored_state(sync_processed, terminal):
    e = env_for(sync_processed, "env.delta_reach=1.0", "env.delta_reach_rot=4.0", "reset.p_init=0.0", "env.segment_timeout=0.0",
                "env.timeout_pad_s=0.05", f"env.timeout_terminal={str(terminal).lower()}")
    td = e.reset()
    td["action"] = torch.zeros(2, e.nu)
    out, td = e.step_and_maybe_reset(td)  # reach completes at once -> segment 1 ("lift")
    for _ in range(3):  # 0.05 s = 2.5 control steps: lift times out
        td["action"] = torch.zeros(2, e.nu)
        out, td = e.step_and_maybe_reset(td)
        if out["next", "done"].all():
            break
    # terminal (default): the timeout is a failure with no future; else truncated and bootstrapped
    assert out["next", "terminated" if terminal else "truncated"].all()
    assert not out["next", "truncated" if terminal else "terminated"].any()
    assert e.start_seg.tolist() == [1, 1] and e.seg.tolist() == [1, 1]  # p_init = 0: from S_0's terminal state
    ep = e.stats.pop()
    assert ep["timeout_rate"] == 1.0 and ep["subgoals_reached_all"] == 1.0
    assert ep["reach_success_rate"] == 1.0 and ep["grasp_and_lift_success_rate"] == 0.0  # 2 reached, 2 lifts timed out


def test_an_object_on_the_table_in_an_in_air_goal_segment_is_a_drop(sync_processed):
    e = env_for(sync_processed)
    td = e.reset()
    e.seg[:] = 2  # "align": the sub-goal holds both objects in the air; they still lie on the table
    td["action"] = torch.zeros(2, e.nu)
    out, _ = e.step_and_maybe_reset(td)
    assert out["next", "terminated"].all()
    assert e.stats.pop()["dropped_rate"] == 1.0


def test_a_nan_world_is_reset_and_counted_never_crashes(sync_processed):
    e = env_for(sync_processed)
    td = e.reset()
    qvel = e.sim.get("qvel").clone()
    qvel[1, 0] = float("nan")
    e.sim.set("qvel", qvel)
    td["action"] = torch.zeros(2, e.nu)
    out, td = e.step_and_maybe_reset(td)
    assert out["next", "terminated"].tolist() == [[False], [True]]
    assert out["next", "reward"][1].item() == 0.0 and torch.isfinite(out["next", "observation"]).all()
    assert torch.isfinite(e.sim.get("qvel")).all()  # world 1 was reset
    assert e.stats.pop()["faults/worlds_reset"] >= 1


def test_a_world_past_max_qvel_is_a_fault_reset_and_counted_and_off_with_null(sync_processed):
    """A peg thrown at 1,000 m/s (a blown-up contact) ends its world as a fault: reward 0, its observation zeroed,
    the world reset, faults/blowup counted and faults/max_qvel the speed; the other world goes on. With
    env.max_qvel=null the same world is only logged."""
    for off in (False, True):
        e = env_for(sync_processed, *(["env.max_qvel=null"] if off else []))
        td = e.reset()
        peg = e.sim.info.object("peg")
        qvel = e.sim.get("qvel").clone()
        qvel[1, peg.dof_adr] = 1000.0  # x, m/s
        e.sim.set("qvel", qvel)
        td["action"] = torch.zeros(2, e.nu)
        out, td = e.step_and_maybe_reset(td)
        stats = e.stats.pop()
        assert stats["faults/max_qvel"] > 500.0
        if off:
            assert stats["faults/blowup"] == 0 and not out["next", "terminated"][1].item()
            continue
        assert out["next", "terminated"].tolist() == [[False], [True]]
        assert out["next", "reward"][1].item() == 0.0 and out["next", "observation"][1].abs().max().item() == 0.0
        assert e.sim.get("qvel")[1].abs().max().item() < 1.0  # reset
        assert stats["faults/blowup"] == 1 and stats["faults/worlds_reset"] == 1


def test_state_dict_round_trip_replays_identically(sync_processed):
    e = env_for(sync_processed, "reset.pos_noise=0.1")
    td = e.reset()
    torch.manual_seed(0)
    for _ in range(3):
        td["action"] = 0.1 * torch.randn(2, e.nu)
        _, td = e.step_and_maybe_reset(td)
    state = e.state_dict()
    actions = [0.1 * torch.randn(2, e.nu) for _ in range(4)]

    def run(td):
        obs = []
        for a in actions:
            td["action"] = a
            _, td = e.step_and_maybe_reset(td)
            obs.append(td["observation"].clone())
        return torch.stack(obs)

    first = run(td.clone())
    e.load_state_dict(state)
    assert torch.equal(run(td.clone()), first)


def test_an_artifact_of_another_task_is_refused(sync_processed):
    cfg = compose_config("+task=async", "sim=mujoco")
    with pytest.raises(ArtifactError, match="processed for task 'sync', not 'async'"):
        make_env(cfg, 1, sync_processed)


def test_a_peg_knocked_over_before_it_is_held_ends_the_episode_as_a_failure(sync_processed):
    e = env_for(sync_processed)
    td = e.reset()
    peg = next(o for o in e.sim.info.objects if o.name == "peg")
    qpos = e.sim.get("qpos").clone()
    # world 1: the 10-cm peg lying on its side on the table (quaternion: 90 deg about x), as the knock leaves it
    qpos[1, peg.qpos_adr + 2] = e.subgoals.table_top + 0.012
    qpos[1, peg.qpos_adr + 3:peg.qpos_adr + 7] = torch.tensor([0.7071, 0.7071, 0.0, 0.0])
    e.sim.set("qpos", qpos)
    e.sim.forward()
    td["action"] = torch.zeros(2, e.nu)
    out, _ = e.step_and_maybe_reset(td)
    assert out["next", "terminated"].tolist() == [[False], [True]]  # reach stage: world 0 goes on
    assert e.stats.pop()["dropped_rate"] == 1.0  # the one ended episode


def test_the_topple_check_can_be_turned_off(sync_processed):
    e = env_for(sync_processed, "env.topple_drop=null")
    td = e.reset()
    peg = next(o for o in e.sim.info.objects if o.name == "peg")
    qpos = e.sim.get("qpos").clone()
    qpos[:, peg.qpos_adr + 2] = e.subgoals.table_top + 0.012
    qpos[:, peg.qpos_adr + 3:peg.qpos_adr + 7] = torch.tensor([0.7071, 0.7071, 0.0, 0.0])
    e.sim.set("qpos", qpos)
    e.sim.forward()
    td["action"] = torch.zeros(2, e.nu)
    out, _ = e.step_and_maybe_reset(td)
    assert not out["next", "terminated"].any()


def test_the_reach_target_is_the_demos_palm_at_the_keyframe_carried_with_the_object(sync_processed):
    """The robot at the prior's keyframe posture: palm on target. The peg (axis-symmetric) moved 5 cm and
    turned: its target moves 5 cm and does not turn; the base turned 90 deg about z: its target turns with it."""
    import math

    e = env_for(sync_processed, n=3)
    e.reset()
    info = e.sim.info
    kf = int(e.prior.seg_end[0])
    qpos = e.sim.get("qpos").clone()
    qpos[:, torch.as_tensor(info.actuator_qpos_adr)] = e.prior.q[kf].double()
    peg, base = (next(o for o in info.objects if o.name == n) for n in ("peg", "base"))
    qpos[1, peg.qpos_adr] += 0.05
    qpos[1, peg.qpos_adr + 3:peg.qpos_adr + 7] = torch.tensor([math.cos(0.3), 0.0, 0.0, math.sin(0.3)])
    qpos[2, base.qpos_adr + 3:base.qpos_adr + 7] = torch.tensor([math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)])
    e.sim.set("qpos", qpos)
    e.sim.forward()
    pq = e.subgoals.quantities(e.reader.read(), torch.zeros(3, dtype=torch.long))
    p_peg = [p for p, (_, o) in enumerate(e.subgoals.pairs) if o == "peg"][0]
    p_base = 1 - p_peg
    assert pq.d_h2o[0].max() < 1e-4  # both palms on their targets: the keyframe with objects at s0
    assert pq.d_h2o[1, p_peg] == pytest.approx(0.05, abs=1e-4) and pq.d_h2o[1, p_base] < 1e-4
    # base turned 90 deg about its origin: the target swings round by |R off - off| = sqrt(2) |off_xy|
    off = e.subgoals.reach_offset[0, p_base]
    assert pq.d_h2o[2, p_base] == pytest.approx(math.sqrt(2) * float(off[:2].norm()), rel=1e-3)
    reached, cond = e.subgoals.reached(pq, torch.zeros(3, dtype=torch.long), {"delta_reach": 0.01, "delta_lift": 0.05,
                                                                              "delta_goal": 0.02})
    assert reached.tolist() == [True, False, False]
    # the policy sees each palm's offset to its target: world 1's peg hand is 5 cm from it, along +x
    obs, names = e.observe(), [n for n, _ in e.obs_layout]
    i = sum(k for _, k in e.obs_layout[:names.index("peg/palm_to_reach_target")])
    assert obs[1, i:i + 3].tolist() == pytest.approx([0.05, 0.0, 0.0], abs=1e-4)
    assert obs[0, i:i + 3].abs().max() < 1e-4


def test_the_reach_asks_for_the_demos_palm_orientation_too(sync_processed):
    """At the keyframe posture both palms are turned as the demo's (error ~0); the peg (axis-symmetric) turned
    about z leaves its target orientation alone, the base turned 90 deg turns its target 90 deg; a wrist
    (Panda joint 7) turned 0.5 rad keeps that palm on its position target but fails the reach's 0.26 rad."""
    import math

    e = env_for(sync_processed, n=4)
    e.reset()
    info = e.sim.info
    qpos = e.sim.get("qpos").clone()
    qpos[:, torch.as_tensor(info.actuator_qpos_adr)] = e.prior.q[int(e.prior.seg_end[0])].double()
    peg, base = (next(o for o in info.objects if o.name == n) for n in ("peg", "base"))
    qpos[1, peg.qpos_adr + 3:peg.qpos_adr + 7] = torch.tensor([math.cos(0.3), 0.0, 0.0, math.sin(0.3)])
    qpos[2, base.qpos_adr + 3:base.qpos_adr + 7] = torch.tensor([math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)])
    p_peg = [p for p, (_, o) in enumerate(e.subgoals.pairs) if o == "peg"][0]
    wrist = info.actuator_joint_names().index(f"{info.robots[e.subgoals.pairs[p_peg][0]].name}/panda_joint7")
    qpos[3, info.actuator_qpos_adr[wrist]] += 0.5
    e.sim.set("qpos", qpos)
    e.sim.forward()
    seg = torch.zeros(4, dtype=torch.long)
    pq = e.subgoals.quantities(e.reader.read(), seg)
    assert pq.rot_h2o[0].max() < 1e-3 and pq.rot_h2o[1].max() < 1e-3
    assert pq.rot_h2o[2, 1 - p_peg] == pytest.approx(math.pi / 2, abs=1e-3)
    assert pq.rot_h2o[3, p_peg] == pytest.approx(0.5, abs=1e-3) and pq.rot_h2o[3, 1 - p_peg] < 1e-3
    # joint 7 turns the hand about the flange axis: the palm frame moves a little with it, so loosen delta_reach
    th = {**e.thresholds(), "delta_reach": 0.05}
    assert th["delta_reach_rot"] == pytest.approx(0.26)
    assert e.subgoals.reached(pq, seg, th)[0].tolist() == [True, True, False, False]
    off = env_for(sync_processed, "env.delta_reach_rot=null", n=1)  # the position alone, as the report's d_h2o
    assert "delta_reach_rot" not in off.thresholds()
    assert e.subgoals.reached(pq, seg, {**off.thresholds(), "delta_reach": 0.05})[0][3]
    # a palm turned exactly as the target in the frame of a base tilted about a slanted axis: no error (a
    # composition in the wrong order or the inverse rotation would not give 0 here, as they do at yaw 0)
    from dataclasses import replace

    from demobot.utils.rotations import quat_mul
    rd = e.reader.read()
    tilt = torch.nn.functional.normalize(torch.tensor([0.9, 0.3, 0.2, 0.25]), dim=0).expand(4, 4)
    turned = replace(rd, quat={**rd.quat, "base": tilt})
    palm = turned.palm_quat.clone()
    palm[:, e.subgoals.pairs[1 - p_peg][0]] = quat_mul(tilt, e.subgoals.reach_quat[0, 1 - p_peg].expand(4, 4))
    errs = e.subgoals.reach_rotation_errors(replace(turned, palm_quat=palm), seg)
    assert errs[:, 1 - p_peg].max() < 1e-3
    # the curriculum sets it (from 0.8 rad) unless the env turned it off
    assert env_for(sync_processed, "+curriculum=reach_rot_threshold", n=1).thresholds()["delta_reach_rot"] == 0.8
    assert "delta_reach_rot" not in env_for(sync_processed, "+curriculum=reach_rot_threshold",
                                            "env.delta_reach_rot=null", n=1).thresholds()


def test_a_run_resumed_with_a_curriculum_it_did_not_have_starts_that_curriculum(sync_processed):
    before = env_for(sync_processed, n=1)  # a checkpoint of a run without reach_rot_threshold
    before.reset()
    after = env_for(sync_processed, "+curriculum=reach_rot_threshold", n=1)
    after.reset()
    after.load_state_dict(before.state_dict())
    assert after.thresholds()["delta_reach_rot"] == pytest.approx(0.8)


def test_grasp_region_keeps_the_surface_the_demos_fingertips_held(sync_processed):
    """env.grasp_region=0.03: r_grasp measures to the base's handle (the post at the bar's end, +y), not to
    its block; a fingertip resting on the block's top is then far from the grasp surface."""
    whole = env_for(sync_processed, n=1)
    e = env_for(sync_processed, "env.grasp_region=0.03", n=1)
    e.reset()
    p_base = [p for p, (_, o) in enumerate(e.subgoals.pairs) if o == "base"][0]
    pts = e.sim.info.object("base").surface_points
    picked = e.subgoals.grasp_points[p_base].cpu().numpy()
    assert whole.subgoals.grasp_points[p_base] is None  # the whole surface: rd.surface itself
    rd_whole = whole.reader.read()
    assert whole.subgoals.grasp_surface(rd_whole, p_base) is rd_whole.surface["base"]
    assert 0 < len(picked) < len(pts) / 4
    assert pts[picked, 1].min() > 0.09  # the post spans y 0.11-0.14 in the base's frame, the block +-0.04
    rd = e.reader.read()
    surface = e.subgoals.grasp_surface(rd, p_base)
    assert surface.shape == (1, len(picked), 3)
    on_block = rd.pos["base"][0] + torch.tensor([0.0, 0.0, 0.05])  # the block's top, 7 cm from the post
    assert torch.cdist(on_block[None, None], surface).min() > 0.06
    assert torch.cdist(on_block[None, None], rd.surface["base"]).min() < 0.02  # 512 random samples: ~1.5 cm apart


# (segment, its condition met where the objects lie, the hold under test, the other stage's hold, bonus key)
_HOLDS = {
    # delta_lift below the table; the goal's hold must not apply to a lift
    "lift": (1, ["env.delta_lift=-1.0"], "lift_hold_s", "env.goal_hold_s=1.0", "reward/lift_bonus"),
    # delta_goal of 10 m (the goal curriculum's start) and drop_height below the table (lying there is no drop);
    # the lift's hold must not apply to align, a goal segment
    "goal": (2, ["curriculum.goal_threshold.start=10.0", "env.drop_height=-1.0"], "goal_hold_s", "env.lift_hold_s=1.0",
             "reward/goal_bonus"),
}


@pytest.mark.parametrize("stage", sorted(_HOLDS))
@pytest.mark.parametrize("hold_s, steps", [(0.0, 1), (0.1, 5)])
def test_hold_counts_a_sub_goal_only_once_it_has_held(sync_processed, stage, hold_s, steps):
    """Every object meets the segment's condition where it lies. With lift_hold_s (goal_hold_s) it must hold
    that long (0.1 s = 5 control steps of 0.02 s) before the segment completes and B_lift (B_goal) pays."""
    seg, met, name, other, key = _HOLDS[stage]
    e = env_for(sync_processed, *met, f"env.{name}={hold_s}", other)
    td = e.reset()
    e.seg[:] = seg
    bonus = []
    for _ in range(steps):
        assert e.seg.tolist() == [seg, seg]
        td["action"] = torch.zeros(2, e.nu)
        out, td = e.step_and_maybe_reset(td)
        bonus.append(e.stats.pop()[key])
    assert e.seg.tolist() == [seg + 1, seg + 1] and e.held.eq(0).all()  # advanced on the last step; the hold restarts
    assert bonus[-1] > 0.0 and sum(bonus[:-1]) == 0.0  # paid once
    if stage == "lift":
        assert bonus[-1] == pytest.approx(200.0)  # B_lift 100 per hand


def test_lift_hold_must_not_be_negative(sync_processed):
    with pytest.raises(Exception, match="lift_hold_s"):
        env_for(sync_processed, "env.lift_hold_s=-0.1")
    with pytest.raises(Exception, match="goal_hold_s"):
        env_for(sync_processed, "env.goal_hold_s=-0.1")


# (segment, its condition met from the start, the min phase under test and its value, the other stage's, bonus key)
_MIN_PHASES = {
    # every hand within reach; the goal's min phase must not apply to a reach
    "reach": (0, ["env.delta_reach=1.0", "env.delta_reach_rot=4.0"], "reach_min_phase", 0.5, "env.goal_min_phase=1.0",
              "reward/reach_bonus"),
    # every object at align's goal where it lies (delta_goal 10 m, drop_height below the table); the reach's min
    # phase must not apply to align, a goal segment
    "goal": (2, ["curriculum.goal_threshold.start=10.0", "env.drop_height=-1.0"], "goal_min_phase", 0.25,
             "env.reach_min_phase=1.0", "reward/goal_bonus"),
}


@pytest.mark.parametrize("stage", sorted(_MIN_PHASES))
def test_min_phase_counts_a_sub_goal_only_once_its_segment_is_that_far_in(sync_processed, stage):
    """The segment's condition holds from the start; with reach_min_phase=0.5 (goal_min_phase=0.25) the segment
    completes (and its bonus pays) on the first step whose end is past that fraction of the demo's segment, not
    before."""
    import math

    seg, met, name, phase, other, key = _MIN_PHASES[stage]
    e = env_for(sync_processed, *met, f"env.{name}={phase}", other)
    td = e.reset()
    e.seg[:] = seg
    need = math.ceil(phase * float(e.prior.seg_duration[seg]) / e.dt - 1e-6)
    assert need > 2
    for step in range(1, need + 1):
        assert e.seg.tolist() == [seg, seg], step
        td["action"] = torch.zeros(2, e.nu)
        out, td = e.step_and_maybe_reset(td)
        bonus = e.stats.pop()[key]
        if step < need:
            assert bonus == 0.0, step
        else:
            assert bonus > 0.0 and (stage != "reach" or bonus == pytest.approx(100.0))  # B_reach 100
    assert e.seg.tolist() == [seg + 1, seg + 1]
    with pytest.raises(Exception, match=name):
        env_for(sync_processed, f"env.{name}=1.5")


def test_switch_blend_starts_the_next_segments_prior_where_the_last_one_stood(sync_processed):
    """The reach completes on the first step, 0.02 s into a ~4 s reach whose prior is far from its keyframe:
    without the blend a_demo jumps to the lift's first frame; with switch_blend_s=0.2 it goes on from where it
    stood and is the lift's own demo again 0.2 s later. A world restored from a stored state starts from the
    posture it stands in."""
    over = ("env.delta_reach=1.0", "env.delta_reach_rot=4.0", "reset.p_init=0.0")
    plain, e = env_for(sync_processed, *over), env_for(sync_processed, *over, "env.switch_blend_s=0.2")
    moved = []
    for env in (plain, e):
        td = env.reset()
        assert env.switch_offset.abs().max() < 1e-6  # s0: the robot stands at the prior's first frame
        stood = env.prior.action(env.seg, torch.full((2,), env.dt))  # the reach's a_demo at the step's end
        td["action"] = torch.zeros(2, env.nu)
        env.step_and_maybe_reset(td)
        assert env.seg.tolist() == [1, 1]
        moved.append(float((env.demo_action() - stood).abs().max()))
    assert moved[0] > 0.1 and moved[1] < 1e-5
    raw = e.prior.action(e.seg, torch.full((2,), 0.2))
    e.seg_t.fill_(0.2)
    assert torch.allclose(e.demo_action(), raw)  # faded out
    e.seg_t.fill_(0.1)
    half = e.prior.action(e.seg, torch.full((2,), 0.1)) + 0.5 * e.switch_offset
    assert torch.allclose(e.demo_action(), half)  # half-way through the fade
    e.reset_worlds(torch.tensor([True, False]))  # p_init = 0: world 0 from segment 0's stored terminal state
    assert int(e.seg[0]) == 1
    assert torch.allclose(e.demo_action()[0], e.reader.read().q[0], atol=1e-5)


def test_switch_blend_into_blends_only_the_named_segments_switch_and_clears_a_stale_offset(sync_processed):
    """env.switch_blend_into=[align]: the reach -> lift switch (the test above's first-step reach) jumps as
    without a blend, and a world entering the lift with an offset left from a blend before starts without it; a
    label the task does not have, or the setting without switch_blend_s, is a one-line error."""
    over = ("env.delta_reach=1.0", "env.delta_reach_rot=4.0", "reset.p_init=0.0", "env.switch_blend_s=0.2")
    e = env_for(sync_processed, *over, "env.switch_blend_into=[align]")
    assert e.blend_into.tolist() == [lb == "align" for lb in e.prior.labels]
    td = e.reset()
    e.switch_offset.fill_(0.3)  # as if a blend into the reach were still fading
    stood = e.prior.action(e.seg, torch.full((2,), e.dt))
    td["action"] = torch.zeros(2, e.nu)
    e.step_and_maybe_reset(td)
    assert e.seg.tolist() == [1, 1]
    assert e.switch_offset.abs().max() == 0.0  # cleared, not kept at 0.3
    assert float((e.demo_action() - stood).abs().max()) > 0.1  # the lift's first frame: the jump
    with pytest.raises(Exception, match="switch_blend_into.*insrt"):
        env_for(sync_processed, *over, "env.switch_blend_into=[insrt]")
    with pytest.raises(Exception, match="switch_blend_into needs env.switch_blend_s"):
        env_for(sync_processed, "env.switch_blend_into=[insert]")


def test_a_lifts_reach_target_is_the_grasp_held_not_the_grasp_plus_the_lift_height(sync_processed):
    """The lift segment's keyframe has the object up in the air: its reach target (the demo's palm there relative
    to the object) is taken at the object's demo pose then, so it is the grasp's, not the lift height above it
    (taken from the object's initial pose it was: r_reach then pulled the palm off the object on the table)."""
    e = env_for(sync_processed, n=1)
    lift = e.prior.labels.index("lift")
    for p, (_, obj) in enumerate(e.subgoals.pairs):
        T = e.prior.object_poses[obj]
        up = float(T[int(e.prior.seg_end[lift])][2, 3] - T[0][2, 3])
        assert up > 0.03  # the demo lifts it, so the old target was off by that much
        # the same grasp, up to the object estimator's error at the lift's keyframe (2 cm on this short demo)
        gap = e.subgoals.reach_offset[lift, p] - e.subgoals.reach_offset[lift - 1, p]
        assert torch.linalg.norm(gap) < 0.03 and abs(float(gap[2])) < up / 2, obj


def test_hold_squeeze_closes_each_hands_flexion_joints_in_goal_segments_only(sync_processed):
    """env.hold_squeeze=0.15: in the goal segments (align on) each hand's 12 Allegro flexion joints get 0.15 rad
    more than a_demo + residual, the spread joints and the arms nothing; in the reach and the lift nothing."""
    plain, e = env_for(sync_processed), env_for(sync_processed, "env.hold_squeeze=0.15")
    flex = [int(a) for r in e.sim.info.robots for a in r.flexion_actuators()]
    assert len(flex) == 24 and all(e.joint_names[a].split("/", 1)[1] in
                                   {f"joint_{k}.0" for k in (1, 2, 3, 5, 6, 7, 9, 10, 11, 13, 14, 15)} for a in flex)
    zero = torch.zeros(2, e.nu)
    for env in (plain, e):
        env.reset()
    for seg, squeezed in ((0, False), (1, False), (2, True), (4, True)):
        plain.seg[:], e.seg[:] = seg, seg
        base, got = plain.targets(zero), e.targets(zero)
        want = torch.zeros(e.nu)
        if squeezed:
            want[flex] = 0.15
        expect = torch.minimum(torch.maximum(base + want, e.q_lo), e.q_hi)  # the joint range still clamps it
        assert torch.allclose(got, expect, atol=1e-6), seg
    assert (e.squeeze[2] > 0).sum() == 24


def test_hold_squeeze_leaves_a_release_alone(async_processed):
    """async: the left hand carries and places the base (squeezed), then releases it on the table (not squeezed:
    the base is down at that segment's start and end); the right hand's handle segments are squeezed."""
    cfg = compose_config("+task=async", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0", "env.hold_squeeze=0.15")
    e = make_env(cfg, 1, async_processed)
    left, right = (torch.as_tensor(r.flexion_actuators()) for r in e.sim.info.robots)
    squeezed = {lab: (bool((e.squeeze[i, left] > 0).all()), bool((e.squeeze[i, right] > 0).all()))
                for i, lab in enumerate(e.prior.labels)}
    assert squeezed["carry_base"] == squeezed["place_base"] == (True, False)
    assert squeezed["release_base"] == (False, False) and squeezed["lift_base"] == (False, False)
    assert all(squeezed[k] == (False, True) for k in ("carry_handle", "align", "pre_insert", "insert"))


def test_finished_robot_residual_false_puts_asyncs_left_arm_on_the_prior_after_the_release(async_processed):
    """env.finished_robot_residual=false on async: the left robot acts in the base's segments 0-4 and in none after,
    so from reach_handle (5) on its joints' targets are the prior's whatever the residual; the right robot, which
    acts in 5-10, keeps its residual in every segment (also before its part starts). The default keeps all."""
    base = ("+task=async", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0")
    e = make_env(compose_config(*base, "env.finished_robot_residual=false"), 2, async_processed)
    assert make_env(compose_config(*base), 1, async_processed).residual_keep is None
    left, right = (torch.as_tensor(r.actuator_ids) for r in e.sim.info.robots)
    arms = [torch.as_tensor(r.actuator_ids[:r.n_arm]) for r in e.sim.info.robots]  # the hands: pre_grasp's too
    e.reset()
    e.seg.copy_(torch.tensor([0, 5]))  # world 0 in reach_base, world 1 in reach_handle
    e.seg_t.zero_()
    residual = torch.full((2, e.nu), 0.1)
    target, _ = e.targets_and_velocity(residual)
    delta = target - e.demo_action().clamp(e.q_lo, e.q_hi)
    free = e.demo_action() + 0.1 < e.q_hi  # joints the limit does not clamp
    both = torch.cat(arms)
    assert torch.allclose(delta[0, both][free[0, both]], torch.tensor(0.1), atol=1e-5)  # seg 0: both arms take it
    assert torch.allclose(delta[1, left], torch.zeros(len(left)), atol=1e-6)  # seg 5: the left robot on the prior
    assert free[1, arms[1]].sum() >= 5 and torch.allclose(delta[1, arms[1]][free[1, arms[1]]], torch.tensor(0.1), atol=1e-5)
    assert e.residual_keep[:5, left].eq(1).all() and e.residual_keep[5:, left].eq(0).all() and e.residual_keep[:, right].eq(1).all()


def test_arm_on_prior_zeroes_every_arms_residual_in_the_named_segments_and_keeps_the_hands(async_processed):
    """env.arm_on_prior=[insert] on async: in the insert (10) both arms' joint targets are the prior's whatever the
    residual, the hands keep theirs; every other segment keeps every residual. A label the task lacks is a one-line
    error naming the setting."""
    from demobot.errors import ConfigError

    base = ("+task=async", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0")
    e = make_env(compose_config(*base, "env.arm_on_prior=[insert]"), 2, async_processed)
    arms = torch.cat([torch.as_tensor(r.actuator_ids[:r.n_arm]) for r in e.sim.info.robots])
    hands = torch.cat([torch.as_tensor(r.actuator_ids[r.n_arm:]) for r in e.sim.info.robots])
    ins = e.prior.labels.index("insert")
    assert e.residual_keep[ins, arms].eq(0).all() and e.residual_keep[ins, hands].eq(1).all()
    assert e.residual_keep[:ins].eq(1).all()
    e.reset()
    e.seg.copy_(torch.tensor([ins - 1, ins]))
    e.seg_t.zero_()
    target, _ = e.targets_and_velocity(torch.full((2, e.nu), 0.1))
    delta = target - e.demo_action().clamp(e.q_lo, e.q_hi)
    free = e.demo_action() + 0.1 < e.q_hi
    assert torch.allclose(delta[1, arms], torch.zeros(len(arms)), atol=1e-6)
    assert free[0, arms].sum() >= 10 and torch.allclose(delta[0, arms][free[0, arms]], torch.tensor(0.1), atol=1e-5)
    with pytest.raises(ConfigError, match="env.arm_on_prior"):
        make_env(compose_config(*base, "env.arm_on_prior=[inserting]"), 1, async_processed)


def test_waiting_robot_residual_false_puts_asyncs_right_arm_on_the_prior_until_the_handles_reach(async_processed):
    """env.waiting_robot_residual=false on async: the right robot acts from reach_handle (5) on and in no segment
    before, so in the base's segments 0-4 its joints' targets are the prior's whatever the residual; the left
    robot keeps its residual throughout. With env.finished_robot_residual=false too, each robot gets it only in
    its own part."""
    base = ("+task=async", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0")
    e = make_env(compose_config(*base, "env.waiting_robot_residual=false"), 2, async_processed)
    left, right = (torch.as_tensor(r.actuator_ids) for r in e.sim.info.robots)
    arms = [torch.as_tensor(r.actuator_ids[:r.n_arm]) for r in e.sim.info.robots]
    assert e.residual_keep[:5, right].eq(0).all() and e.residual_keep[5:, right].eq(1).all()
    assert e.residual_keep[:, left].eq(1).all()
    e.reset()
    e.seg.copy_(torch.tensor([2, 6]))  # world 0 in carry_base, world 1 in lift_handle
    e.seg_t.zero_()
    target, _ = e.targets_and_velocity(torch.full((2, e.nu), 0.1))
    delta = target - e.demo_action().clamp(e.q_lo, e.q_hi)
    free = e.demo_action() + 0.1 < e.q_hi
    assert torch.allclose(delta[0, arms[1]], torch.zeros(len(arms[1])), atol=1e-6)  # seg 2: the right arm on the prior
    assert free[0, arms[0]].sum() >= 5 and torch.allclose(delta[0, arms[0]][free[0, arms[0]]], torch.tensor(0.1), atol=1e-5)
    assert free[1, arms[1]].sum() >= 5 and torch.allclose(delta[1, arms[1]][free[1, arms[1]]], torch.tensor(0.1), atol=1e-5)
    both = make_env(compose_config(*base, "env.waiting_robot_residual=false", "env.finished_robot_residual=false"), 1,
                    async_processed)
    assert both.residual_keep[:5, left].eq(1).all() and both.residual_keep[5:, left].eq(0).all()
    assert both.residual_keep[:5, right].eq(0).all() and both.residual_keep[5:, right].eq(1).all()


def test_a_reach_curriculum_on_asyncs_handle_reach_alone_leaves_the_base_reach_at_1cm(async_processed):
    """``curriculum.reach_threshold.segments=[reach_handle]`` on async: a palm 3 cm off its target (turned 0)
    meets the handle's reach at the curriculum's 5 cm and not the base's, which keeps env.delta_reach's 1 cm;
    the stats report each segment's own attempts; a label the task lacks is refused by name."""
    from demobot.envs.subgoals import PairQuantities
    from demobot.errors import ConfigError
    base = ("+task=async", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0", "+curriculum=reach_threshold")
    e = make_env(compose_config(*base, "curriculum.reach_threshold.segments=[reach_handle]"), 2, async_processed)
    assert e.thresholds()["delta_reach"] == pytest.approx(0.01)
    assert e.thresholds()["delta_reach@reach_handle"] == pytest.approx(0.05)
    seg = torch.tensor([0, 5])  # reach_base, reach_handle
    th = per_world_thresholds(e.thresholds(), seg, e.prior.labels)
    P = len(e.subgoals.pairs)
    pq = PairQuantities(torch.full((2, P), 0.03), torch.zeros(2, P), torch.zeros(2, P, 3), torch.zeros(2, P),
                        torch.full((2, P), 1.0), {})
    done, _ = e.subgoals.reached(pq, seg, th)
    assert done.tolist() == [False, True]
    e.reset()
    e.step(e.reset().set("action", torch.zeros(2, e.nu)))
    stats = e.stats.pop()
    assert "segment/reach_handle_attempts" in stats and "segment/reach_base_success_rate" in stats
    with pytest.raises(ConfigError, match=r"curriculum.reach_threshold.segments: \['reach_door'\]"):
        make_env(compose_config(*base, "curriculum.reach_threshold.segments=[reach_door]"), 1, async_processed)


def test_hold_squeeze_must_be_positive(sync_processed):
    from demobot.errors import ConfigError
    with pytest.raises(ConfigError, match="env.hold_squeeze"):
        env_for(sync_processed, "env.hold_squeeze=0")


def test_goal_relative_scores_the_peg_against_the_base_in_syncs_goal_segments(sync_processed):
    """+reward_term=goal_relative on sync: the base's frame comes from three of its keypoints (the largest
    triangle), the term pays in the peg's pair only, and at the demo's own sub-goal poses it is at its top; 1 cm
    off, 1 - tanh(1)."""
    from demobot.envs.rewards import assembly_frame, pair_context
    e = env_for(sync_processed, "+reward_term=[goal_relative,goal_axis]")
    peg, hole, ids = e.assembly_frame
    assert (peg, hole) == ("peg", "base") and len(set(ids.tolist())) == 3
    term = e.c.rewards.terms["goal_relative"]
    goal = {o: e.prior.goals[o][torch.tensor([2, 4])] for o in ("base", "peg")}  # the align's and the insert's
    stage = torch.full((2,), 2)  # goal
    kw = dict(partner_frame=goal["base"][:, ids], partner_goal_frame=goal["base"][:, ids])
    ctx = pair_context(e.reader.read(), 1, "peg", goal["peg"], torch.zeros(2), stage, {}, {}, **kw)
    ctx.object_keypoints = goal["peg"]  # the peg where the demo has it: relative distance 0
    assert torch.allclose(term.value(ctx), torch.ones(2), atol=1e-5)
    axis = e.c.rewards.terms["goal_axis"]  # the upper keypoint's offset, std 3 cm
    assert torch.allclose(axis.value(ctx), torch.ones(2), atol=1e-5)
    ctx.object_keypoints = goal["peg"] + torch.tensor([0.0, 0.01, 0.0])  # 1 cm off, the base where it should be
    assert torch.allclose(term.value(ctx), torch.full((2,), 1 - math.tanh(1.0)), atol=1e-4)
    assert torch.allclose(axis.value(ctx), torch.full((2,), 1 - math.tanh(1 / 3)), atol=1e-4)
    # the base's own pair has no partner: the term is 0 there whatever the poses
    ctx = pair_context(e.reader.read(), 0, "base", goal["base"], torch.zeros(2), stage, {}, {})
    assert term.value(ctx).tolist() == [0.0, 0.0]
    # a task without an assembly frames nothing
    assert assembly_frame(type("T", (), {"assembly": {}, "task_name": "t"})(), e.sim.info) is None


def test_reach_twist_free_ignores_the_palms_turn_about_the_pegs_axis(sync_processed):
    """env.reach_twist_free=[peg]: the palm at the reach target turned 40 deg about the upright peg's axis has no
    reach rotation error (the full rotation's is 40 deg); tilted 20 deg about a horizontal axis it keeps 20 deg."""
    import math
    from dataclasses import replace

    from demobot.errors import ConfigError
    from demobot.utils.rotations import quat_mul

    full, free = env_for(sync_processed, n=1), env_for(sync_processed, "env.reach_twist_free=[peg]", n=1)
    free.reset()
    rd = free.reader.read()
    p = [i for i, (_, o) in enumerate(free.subgoals.pairs) if o == "peg"][0]
    seg = torch.zeros(1, dtype=torch.long)
    target = free.subgoals.reach_quat[0, p].view(1, 4)  # world axes: the peg is axis-symmetric
    axis = torch.nn.functional.normalize(rd.kp["peg"][:, -1] - rd.kp["peg"][:, 0], dim=-1)[0]
    assert float(axis[2]) > 0.999  # the peg stands upright at s0

    def about(ax, deg):
        h = math.radians(deg) / 2
        return torch.tensor([[math.cos(h), *(math.sin(h) * torch.as_tensor(ax, dtype=torch.float32)).tolist()]])

    for turn, want_free, want_full in ((about(axis, 40.0), 0.0, 40.0), (about([1.0, 0.0, 0.0], 20.0), 20.0, 20.0)):
        palm = rd.palm_quat.clone()
        palm[:, free.subgoals.pairs[p][0]] = quat_mul(turn, target)  # turned in world axes
        turned = replace(rd, palm_quat=palm)
        assert math.degrees(float(free.subgoals.reach_rotation_errors(turned, seg)[0, p])) == pytest.approx(want_free, abs=0.05)
        assert math.degrees(float(full.subgoals.reach_rotation_errors(turned, seg)[0, p])) == pytest.approx(want_full, abs=0.05)
    with pytest.raises(ConfigError, match="not axis-symmetric"):
        env_for(sync_processed, "env.reach_twist_free=[base]", n=1)
    with pytest.raises(ConfigError, match="reach_twist_free"):
        env_for(sync_processed, "env.reach_twist_free=[cup]", n=1)
