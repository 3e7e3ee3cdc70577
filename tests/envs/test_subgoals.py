import math

import pytest
import torch

from demobot.envs.build import make_env
from demobot.envs.subgoals import per_world_thresholds
from tests.conftest import compose_config


def test_per_world_thresholds_puts_a_segments_threshold_on_the_worlds_in_that_segment():
    th = {"delta_reach": 0.01, "delta_reach@reach_handle": 0.05, "delta_goal": 0.002,
          "delta_reach_rot@reach_handle": 0.8}
    out = per_world_thresholds(th, torch.tensor([0, 5, 5, 2]), ["reach_base", "lift", "carry", "place", "release",
                                                                  "reach_handle"])
    assert out["delta_goal"] == 0.002 and "delta_reach_rot" not in out  # off (env.delta_reach_rot=null): dropped
    assert out["delta_reach"].tolist() == pytest.approx([0.01, 0.05, 0.05, 0.01])
    assert set(out) == {"delta_reach", "delta_goal"}


def _rot_z(points: torch.Tensor, about: torch.Tensor, angle: float) -> torch.Tensor:
    c, s = math.cos(angle), math.sin(angle)
    rot = torch.tensor([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return (points - about) @ rot.T + about


def test_assembly_goal_hole_carries_the_pegs_goal_with_the_base(sync_processed):
    """env.assembly_goal=hole on sync (task.assembly.from: pre_insert): from the pre-insert on, the peg's goal is
    the demo's relative to the base, carried to where the base is: the base 1 cm off and turned 90 deg about
    its own corner moves the goal the same way; before the pre-insert, and with assembly_goal=world, the goal is
    the demo's keypoints. The observation and the rewards read the same keypoints (SubGoals.goal_keypoints)."""
    from types import SimpleNamespace

    e = make_env(compose_config("+task=sync", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0",
                                "env.assembly_goal=hole"), 2, sync_processed)
    labels = [s.label for s in e.task.segments]
    early, late = labels.index("pre_insert") - 1, labels.index("insert")
    seg = torch.tensor([early, late])
    base = e.prior.goals["base"][seg]  # [2, K, 3] the base where the demo has it at each keyframe
    same = e.subgoals.goal_keypoints(SimpleNamespace(kp={"base": base}), seg, "peg")
    assert torch.allclose(same, e.prior.goals["peg"][seg], atol=1e-5)
    corner = base[:, :1]
    moved = _rot_z(base, corner, math.pi / 2) + torch.tensor([0.0, 0.01, 0.0])
    got = e.subgoals.goal_keypoints(SimpleNamespace(kp={"base": moved}), seg, "peg")
    assert torch.allclose(got[0], e.prior.goals["peg"][early], atol=1e-6)  # before the assembly: the demo's
    want = _rot_z(e.prior.goals["peg"][late], corner[1], math.pi / 2) + torch.tensor([0.0, 0.01, 0.0])
    assert torch.allclose(got[1], want, atol=1e-4)
    assert torch.allclose(e.subgoals.goal_keypoints(SimpleNamespace(kp={"base": moved}), seg, "base"),
                          e.prior.goals["base"][seg])  # the base's own goal stays the demo's
    world = make_env(compose_config("+task=sync", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0"), 2,
                     sync_processed)
    assert torch.equal(world.subgoals.goal_keypoints(SimpleNamespace(kp={"base": moved}), seg, "peg"),
                       world.prior.goals["peg"][seg])


def test_assembly_goal_must_be_world_or_hole(sync_processed):
    from demobot.errors import ConfigError
    with pytest.raises(ConfigError, match="env.assembly_goal"):
        make_env(compose_config("+task=sync", "sim=mujoco", "env.assembly_goal=table"), 1, sync_processed)


def test_reach_path_targets_follow_the_demos_palm_carried_with_the_object(sync_processed):
    """SubGoals.reach_path_targets on sync's first reach: at the segment's keyframe time (and past it) it is the
    reach target; at its first frame it is the demo's palm there (the prior's posture's palm, nowhere near the
    object); an object moved 2 cm moves both by 2 cm (the peg is axis-symmetric: world axes)."""
    from types import SimpleNamespace

    e = make_env(compose_config("+task=sync", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0"), 2,
                 sync_processed)
    sg, pr = e.subgoals, e.prior
    seg = torch.tensor([0, 0])
    key_t = float(pr.seg_end[0] - pr.seg_start[0]) / pr.fps
    rd = e.reader.read()
    at_key = sg.reach_path_targets(rd, seg, torch.tensor([key_t, key_t + 5.0]))
    assert torch.allclose(at_key[0], sg.reach_targets(rd, seg)[0], atol=1e-5)
    assert torch.allclose(at_key[1], at_key[0], atol=1e-6)  # held at the keyframe after the demo's time
    start = sg.reach_path_targets(rd, seg, torch.zeros(2))
    assert (torch.linalg.norm(start - at_key, dim=-1) > 0.05).all()  # the demo's hand starts away from the grasp
    shift = torch.tensor([0.02, -0.01, 0.0])
    moved = SimpleNamespace(pos={k: v + shift for k, v in rd.pos.items()}, quat=rd.quat)
    assert torch.allclose(sg.reach_path_targets(moved, seg, torch.zeros(2)), start + shift, atol=1e-6)


def test_reach_path_term_is_paid_on_the_demos_palm_now_in_the_reach_pairs(sync_processed):
    """pair_rewards with +reward_term=reach_path: in sync's first reach (both hands act) the term is the sum over the
    acting pairs of 1 - tanh(|palm - reach_path_target| / 0.1), the target taken at the env's clock."""
    from demobot.envs.rewards import pair_rewards
    from demobot.envs.subgoals import per_world_thresholds

    e = make_env(compose_config("+task=sync", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0",
                                "+reward_term=reach_path"), 2, sync_processed)
    e.reset()
    e.seg_t.fill_(0.5)  # half a second into the reach
    rd = e.reader.read()
    seg = e.seg.clone()
    th = per_world_thresholds(e.thresholds(), seg, e.prior.labels)
    _, parts = pair_rewards(e, rd, e.subgoals.quantities(rd, seg), seg, th, {})
    target = e.subgoals.reach_path_targets(rd, seg, e.seg_t)
    d = torch.linalg.norm(e.subgoals.palms(rd) - target, dim=-1)  # [N, P]
    on = e.subgoals.active[seg].float()
    want = ((1 - torch.tanh(d / 0.1)) * on).sum(1)
    assert torch.allclose(parts["reach_path"], want, atol=1e-6) and (want > 0).all()
