"""Registry ``segmenter``.

Contract: ``segment(q [T,nq], object_poses {name: [T,4,4]}, keyframes [(frame, label)]) -> list[Segment]``
where each segment holds its trajectory chunk and the object sub-goal at its closing keyframe.
"""
from demobot.registry import Registry

SEGMENTER = Registry("segmenter", "segment(q [T,nq], object poses, keyframes) -> [Segment(chunk, sub-goal)]",
                     methods=("segment",))
