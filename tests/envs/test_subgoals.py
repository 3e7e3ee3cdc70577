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
