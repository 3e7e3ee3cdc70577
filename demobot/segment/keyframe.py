"""``segmenter=keyframe``: report algorithm 1, demonstration replay and segmentation.

Frames are buffered in order; at each keyframe k the buffer up to and including k becomes segment
S = (B, g) with sub-goal g = every object's pose at k, and the buffer is cleared. Frames after the
last keyframe belong to no segment (as in the algorithm).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from demobot.errors import ConfigError
from demobot.segment.registry import SEGMENTER


@dataclass
class Segment:
    label: str
    start: int  # first frame of the chunk
    end: int  # the closing keyframe (inclusive)
    q: np.ndarray  # [end-start+1, nq] full-body joint trajectory of the chunk
    goal: dict  # object name -> [4,4] world pose at the closing keyframe


@SEGMENTER.register("keyframe")
class KeyframeSegmenter:
    def segment(self, q, object_poses, keyframes) -> list[Segment]:
        q = np.asarray(q)
        T = len(q)
        frames = [int(k[0]) for k in keyframes]
        if not frames:
            raise ConfigError("segmenter: the demo has no keyframes")
        if frames != sorted(set(frames)):
            raise ConfigError(f"segmenter: keyframes must be strictly increasing, got {frames}")
        if frames[0] < 0 or frames[-1] >= T:
            raise ConfigError(f"segmenter: keyframes {frames} outside the trajectory's {T} frames")
        for name, poses in object_poses.items():
            if len(poses) != T:
                raise ConfigError(f"segmenter: object '{name}' has {len(poses)} poses for {T} frames")
        segments, start = [], 0
        for (frame, label) in ((int(k[0]), str(k[1])) for k in keyframes):
            segments.append(Segment(label=label, start=start, end=frame, q=q[start:frame + 1].copy(),
                                    goal={n: np.asarray(p[frame]).copy() for n, p in object_poses.items()}))
            start = frame + 1
        return segments
