"""What a reward term sees, and the manager that sums the configured terms."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import torch

from demobot.errors import ConfigError
from demobot.tasks.spec import STAGE_TYPES
from demobot.utils.frames import in_frame


@dataclass
class RewardContext:
    """Batched quantities of the acting hand and its object at one control step; all [N, ...]."""

    hand_pos: torch.Tensor  # [N,3] palm (the hand's end-effector)
    fingertips: torch.Tensor  # [N,F,3]
    object_com: torch.Tensor  # [N,3]
    object_surface: torch.Tensor  # [N,P,3] points sampled on the object's surface
    object_keypoints: torch.Tensor  # [N,K,3]
    goal_keypoints: torch.Tensor  # [N,K,3]
    object_height: torch.Tensor  # [N] height of the object's lowest keypoint above the table top
    stage: torch.Tensor  # [N] long, index into STAGE_TYPES
    events: dict = field(default_factory=dict)  # task events as [N] bool: "goal_left", "switch", ...
    thresholds: dict = field(default_factory=dict)  # current curriculum thresholds (delta_goal, ...)
    # [N,3] where the palm should be to grasp (the env's: the demo's palm at the keyframe, carried with the
    # object); None = the object's centre of mass
    reach_target: torch.Tensor | None = None
    # [N,3] where the demo's palm is at this step of the segment, carried with the object (SubGoals.reach_path_targets);
    # None: not computed (no term asks for it, or no env)
    reach_path_target: torch.Tensor | None = None
    # [N,3,3] in the peg's context of a task with an assembly (task.assembly: peg, hole): three of the hole
    # object's keypoints that span its frame, now and at the sub-goal; None for every other pair
    partner_frame: torch.Tensor | None = None
    partner_goal_frame: torch.Tensor | None = None

    def d_h2o(self) -> torch.Tensor:
        """Palm to the reach target (or to the object's centre of mass without one)."""
        target = self.object_com if self.reach_target is None else self.reach_target
        return torch.linalg.norm(self.hand_pos - target, dim=-1)

    def d_h2path(self) -> torch.Tensor:
        """Palm to where the demo's palm is now, carried with the object (to the reach target without it)."""
        if self.reach_path_target is None:
            return self.d_h2o()
        return torch.linalg.norm(self.hand_pos - self.reach_path_target, dim=-1)

    def d_f2o(self) -> torch.Tensor:
        """Mean over fingertips of the distance to the closest sampled surface point."""
        d = torch.cdist(self.fingertips, self.object_surface)  # [N,F,P]
        return d.min(dim=-1).values.mean(dim=-1)

    def d_goal(self) -> torch.Tensor:
        return torch.linalg.norm(self.object_keypoints - self.goal_keypoints, dim=-1).mean(dim=-1)

    def d_goal_in_partner(self, lateral: bool = False, keypoints=None) -> torch.Tensor | None:
        """d_goal with the object's keypoints and the sub-goal's each expressed in the partner's frame (its
        frame now, and at the sub-goal): how far the peg is from where the demo has it *relative to the hole*,
        whatever the two are off in the world together. ``lateral``: only each keypoint's offset across the
        sub-goal's peg axis (its first to its last keypoint, on the axis of an axis-symmetric peg), the part an
        insertion must get right before the peg comes down; the offset along it is the goal terms'.
        ``keypoints``: the indices of the object's keypoints to average over (all when None), e.g. the end that
        leads into the hole. None where the pair has no partner."""
        if self.partner_frame is None:
            return None
        here = in_frame(self.object_keypoints, self.partner_frame)
        goal = in_frame(self.goal_keypoints, self.partner_goal_frame)
        off = here - goal
        if lateral:
            axis = torch.nn.functional.normalize(goal[:, -1] - goal[:, 0], dim=-1).unsqueeze(1)  # [N,1,3]
            off = off - (off * axis).sum(-1, keepdim=True) * axis
        if keypoints is not None:
            off = off[:, list(keypoints)]
        return torch.linalg.norm(off, dim=-1).mean(dim=-1)


class RewardTerm:
    """One row of table 2. Subclasses implement :meth:`value`."""

    def __init__(self, scale: float = 1.0, stages: Sequence[str] = STAGE_TYPES):
        unknown = [s for s in stages if s not in STAGE_TYPES]
        if unknown:
            raise ConfigError(f"{type(self).__name__}: unknown stages {unknown}, use {list(STAGE_TYPES)}")
        self.scale = float(scale)
        self.stages = tuple(stages)
        self._mask = torch.tensor([s in self.stages for s in STAGE_TYPES])

    def value(self, ctx: RewardContext) -> torch.Tensor:
        raise NotImplementedError(f"{type(self).__name__} must implement value(ctx)")

    def __call__(self, ctx: RewardContext) -> torch.Tensor:
        """Scaled term, zero where the world's current stage is not one of ``stages``."""
        if self._mask.device != ctx.stage.device:  # once: a copy per step would be a host-to-device transfer
            self._mask = self._mask.to(ctx.stage.device)
        active = self._mask[ctx.stage]
        return torch.where(active, self.scale * self.value(ctx), torch.zeros((), device=ctx.stage.device))


class RewardManager:
    """Sums the configured terms and keeps each one for logging."""

    def __init__(self, terms: Mapping[str, RewardTerm]):
        if not terms:
            raise ConfigError("reward_term: no reward terms configured")
        self.terms = dict(terms)
        # a term scores the palm against the demo's path (reach_path): the env computes that target only then
        self.uses_reach_path = any(getattr(t, "uses_reach_path", False) for t in self.terms.values())

    def __call__(self, ctx: RewardContext) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
        parts = {name: term(ctx) for name, term in self.terms.items()}
        return torch.stack(list(parts.values())).sum(0), parts
