import pytest
import torch

from demobot.envs.subgoals import per_world_thresholds


def test_per_world_thresholds_puts_a_segments_threshold_on_the_worlds_in_that_segment():
    th = {"delta_reach": 0.01, "delta_reach@reach_handle": 0.05, "delta_goal": 0.002,
          "delta_reach_rot@reach_handle": 0.8}
    out = per_world_thresholds(th, torch.tensor([0, 5, 5, 2]), ["reach_base", "lift", "carry", "place", "release",
                                                                  "reach_handle"])
    assert out["delta_goal"] == 0.002 and "delta_reach_rot" not in out  # off (env.delta_reach_rot=null): dropped
    assert out["delta_reach"].tolist() == pytest.approx([0.01, 0.05, 0.05, 0.01])
    assert set(out) == {"delta_reach", "delta_goal"}
