"""The motion prior the environment replays: the processed demo's joint targets and segments as tensors.

a_demo(t) interpolates the demo's full-body targets q [T, nu] linearly between frames. With temporal
segments (the full method), t runs from the start of the world's current segment, so a_demo restarts
at the segment's first frame whenever a sub-goal is reached; without them (``no_segment``) t is the
episode's global time. ``no_prior`` replaces q by the home pose at every frame.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from demobot.errors import ConfigError
from demobot.pipeline.artifact import ArtifactError, load_processed
from demobot.tasks.spec import STAGE_TYPES, TaskSpec


@dataclass
class MotionPrior:
    q: torch.Tensor  # [T, nu] demo joint targets in actuator order
    fps: float
    seg_start: torch.Tensor  # [S] long, first frame of each segment
    seg_end: torch.Tensor  # [S] long, closing keyframe (inclusive)
    seg_stage: torch.Tensor  # [S] long, index into STAGE_TYPES
    goals: dict  # object name -> [S, K, 3] sub-goal keypoints at each segment's closing keyframe (world)
    labels: list
    source: str
    object_poses: dict = field(default_factory=dict)  # object name -> [T, 4, 4] demo world poses (numpy, host)

    @property
    def num_segments(self) -> int:
        return len(self.labels)

    @property
    def seg_duration(self) -> torch.Tensor:
        """[S] seconds of demo in each segment."""
        return (self.seg_end - self.seg_start + 1).float() / self.fps

    @property
    def duration(self) -> float:
        return float(self.seg_end[-1] + 1) / self.fps

    def action(self, seg: torch.Tensor, t: torch.Tensor, segmented: bool = True) -> torch.Tensor:
        """a_demo [N, nu] at time t [N] (s) into segment seg [N], or into the episode if not segmented."""
        if segmented:
            first, last = self.seg_start[seg], self.seg_end[seg]
        else:
            first, last = torch.zeros_like(seg), self.seg_end[-1].expand_as(seg)
        f = first.float() + t * self.fps
        f = torch.minimum(f, last.float())  # hold the segment's last frame once its demo time is over
        lo = f.floor().long()
        hi = torch.minimum(lo + 1, last)
        w = (f - lo.float()).unsqueeze(1)
        return (1 - w) * self.q[lo] + w * self.q[hi]

    def to(self, device) -> "MotionPrior":
        move = {k: getattr(self, k).to(device) for k in ("q", "seg_start", "seg_end", "seg_stage")}
        return MotionPrior(**move, fps=self.fps, goals={k: v.to(device) for k, v in self.goals.items()},
                           labels=self.labels, source=self.source, object_poses=self.object_poses)

    def without_demo(self, home: torch.Tensor) -> "MotionPrior":
        """The ``no_prior`` variant: the same segments and sub-goals, a_demo = home at every frame."""
        return MotionPrior(home.to(self.q).expand_as(self.q).clone(), self.fps, self.seg_start, self.seg_end,
                           self.seg_stage, self.goals, self.labels, self.source + " (no prior: home pose)",
                           self.object_poses)


def load_prior(root, task: TaskSpec, joint_names: list[str]) -> MotionPrior:
    """Read a processed-demo artifact and check it belongs to ``task`` and this scene's joints."""
    root = Path(root)
    meta, arrays = load_processed(root, task=task.task_name, joint_names=joint_names)
    segs = meta["segments"]
    labels = [s["label"] for s in segs]
    expected = [s.label for s in task.segments]
    if labels != expected:
        raise ArtifactError(f"{root}/processed.json: segments {labels} differ from task '{task.task_name}''s "
                            f"{expected} (processed with another task version?)")
    q = arrays["q"]
    if not np.isfinite(q).all():
        raise ArtifactError(f"{root}/processed.npz: field 'q' holds non-finite joint targets")
    goals = {}
    for o in task.objects:
        keys = [f"goal_{i}_{o.name}" for i in range(len(segs))]
        missing = [k for k in keys if k not in arrays]
        if missing:
            raise ArtifactError(f"{root}/processed.npz: missing field '{missing[0]}'")
        goals[o.name] = torch.as_tensor(np.stack([arrays[k] for k in keys]), dtype=torch.float32)
    if segs[-1]["end"] >= len(q):
        raise ArtifactError(f"{root}/processed.json: segment '{labels[-1]}' ends at frame {segs[-1]['end']}, "
                            f"past the {len(q)} frames of q")
    if any(s.stage not in STAGE_TYPES for s in task.segments):
        raise ConfigError(f"task '{task.task_name}': a segment has an unknown stage")
    return MotionPrior(
        q=torch.as_tensor(q, dtype=torch.float32), fps=float(meta["fps"]),
        seg_start=torch.tensor([s["start"] for s in segs]), seg_end=torch.tensor([s["end"] for s in segs]),
        seg_stage=torch.tensor([STAGE_TYPES.index(s.stage) for s in task.segments]), goals=goals,
        labels=labels, source=str(root),
        object_poses={o.name: arrays[f"object_{o.name}"] for o in task.objects if f"object_{o.name}" in arrays})
