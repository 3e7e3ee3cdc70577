"""Curriculum base: by default it controls nothing."""
from __future__ import annotations

import torch


class Curriculum:
    def update(self, stats: dict) -> None:
        pass

    def hold(self, iterations: int) -> None:
        """Do not judge the next ``iterations`` updates: the worlds are fresh (a warm start) and the first
        segments to end are not a sample of the policy's rate."""

    def finish(self) -> None:
        """Jump to the curriculum's end (evaluation asks for the task's final precision)."""

    def thresholds(self) -> dict:
        return {}

    def modify_targets(self, q_des: torch.Tensor, stage: torch.Tensor, hand_dims: torch.Tensor,
                       open_pose: torch.Tensor) -> torch.Tensor:
        return q_des

    def state_dict(self) -> dict:
        return {}

    def load_state_dict(self, state: dict) -> None:
        pass
