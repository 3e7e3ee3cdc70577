import numpy as np
import pytest

from demobot.errors import ConfigError
from demobot.segment.keyframe import KeyframeSegmenter


def test_algorithm_1_chunks_and_subgoals():
    T = 10
    q = np.arange(T)[:, None] * np.ones((1, 3))
    poses = {"peg": np.stack([np.eye(4) + np.diag([0, 0, 0, 0]) for _ in range(T)])}
    for t in range(T):
        poses["peg"][t, 2, 3] = 0.01 * t
    segs = KeyframeSegmenter().segment(q, poses, [(3, "grasp"), (7, "lift")])
    assert [(s.label, s.start, s.end, len(s.q)) for s in segs] == [("grasp", 0, 3, 4), ("lift", 4, 7, 4)]
    assert segs[1].goal["peg"][2, 3] == pytest.approx(0.07)
    assert segs[1].q[0, 0] == 4


@pytest.mark.parametrize("kf, msg", [([], "no keyframes"), ([(5, "a"), (2, "b")], "strictly increasing"),
                                     ([(12, "a")], "outside")])
def test_bad_keyframes(kf, msg):
    with pytest.raises(ConfigError, match=msg):
        KeyframeSegmenter().segment(np.zeros((10, 2)), {}, kf)
