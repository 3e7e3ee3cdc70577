"""A frame spanned by three points, and points carried into and out of it (batched, torch).

Gram-Schmidt rather than an SVD so that it runs in a captured CUDA graph. Used for an assembly's two parts:
the peg's keypoints in the hole object's keypoint frame (the goal_relative reward, env.assembly_goal=hole).
"""
from __future__ import annotations

import torch


def frame_axes(frame: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """``frame`` [N, 3, 3] three points -> (origin [N, 3], rotation [N, 3, 3] whose columns are the axes: x
    towards the second point, z normal to the three)."""
    o, a, b = frame[:, 0], frame[:, 1], frame[:, 2]
    x = torch.nn.functional.normalize(a - o, dim=-1)
    z = torch.nn.functional.normalize(torch.linalg.cross(x, b - o), dim=-1)
    return o, torch.stack([x, torch.linalg.cross(z, x), z], dim=-1)


def in_frame(points: torch.Tensor, frame: torch.Tensor) -> torch.Tensor:
    """[N, K, 3] world points in the frame that three points [N, 3, 3] span."""
    o, rot = frame_axes(frame)
    return (points - o.unsqueeze(1)) @ rot


def from_frame(local: torch.Tensor, frame: torch.Tensor) -> torch.Tensor:
    """[N, K, 3] points given in the frame that three points [N, 3, 3] span, back in the world (in_frame's inverse)."""
    o, rot = frame_axes(frame)
    return local @ rot.transpose(1, 2) + o.unsqueeze(1)
