"""Curriculum base: by default it controls nothing."""
from __future__ import annotations

import torch


class Curriculum:
    def update(self, stats: dict) -> None:
        pass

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
