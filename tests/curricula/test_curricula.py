import pytest
import torch

from demobot.curricula.goal_threshold import GoalThreshold
from demobot.curricula.pre_grasp import PreGrasp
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
