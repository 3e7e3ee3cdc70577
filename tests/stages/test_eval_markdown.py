"""stage=eval's eval.md: besides the mean, where the episodes stopped and how they ended there."""
from demobot.stages.eval import _markdown


def _summary(**kw):
    per = {"subgoals": [5, 5, 5, 2, 11], "success": [False, False, False, False, True],
           "dropped": [True, False, True, False, False], "timeout": [False, True, False, True, False]}
    return {"task": "async", "policy": "p.pt", "sim": "mujoco", "episodes": 5, "thresholds": {"delta_goal": 0.013},
            "subgoals_reached_mean": 5.6, "subgoals_reached_std": 2.9, "sub_goals": 11, "success_rate": 0.2,
            "per_episode": per, **kw}


def test_eval_md_counts_where_the_episodes_stopped_and_how():
    labels = ["reach_base", "lift_base", "carry_base", "place_base", "release_base", "reach_handle", "lift_handle",
              "carry_handle", "align", "pre_insert", "insert"]
    md = _markdown(_summary(segments=labels))
    assert "| 4.86" not in md and "| 5.60 ± 2.90 / 11 | 20 % |" in md
    assert "| 2 | carry_base | 1 | 1 | 0 |" in md  # stopped in the segment after its last sub-goal, on the timeout
    assert "| 5 | reach_handle | 3 | 1 | 2 |" in md  # two ended early (an object knocked over), one timed out
    assert "| 11 | (succeeded) | 1 | 0 | 0 |" in md


def test_eval_md_without_segment_labels_names_the_segment_by_index():
    """An eval.json written before the labels were stored still renders."""
    assert "| 5 | segment 5 | 3 | 1 | 2 |" in _markdown(_summary())


def test_eval_md_gives_a_segments_threshold_in_its_own_unit():
    """A curriculum with ``segments`` keys its threshold ``<key>@<label>``: a turn stays in rad, a distance in cm."""
    md = _markdown(_summary(thresholds={"delta_reach": 0.01, "delta_reach@reach_handle": 0.05,
                                        "delta_reach_rot@reach_handle": 0.8}))
    assert "delta_reach 1 cm, delta_reach@reach_handle 5 cm, delta_reach_rot@reach_handle 0.8 rad" in md
