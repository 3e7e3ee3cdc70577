"""Learning curves: each seed's sub-goals reached vs environment steps, then their mean and std over seeds."""
from __future__ import annotations

import math

import numpy as np

Y = "subgoals_reached"  # episodes that ended in the iteration and started from s0 (the report's y-axis)
X = "env_steps"


def seed_curve(rows: list[dict], smooth: int = 1, y: str = Y) -> tuple[np.ndarray, np.ndarray]:
    """(env_steps, sub-goals) of one seed's iterations that ended an episode (NaN rows skipped), with a
    trailing rolling mean over ``smooth`` such iterations (few episodes end per iteration: the raw curve is noisy).
    ``y``: another metric's column instead of sub-goals, with the same skipping and smoothing."""
    pts = [(float(r[X]), float(r[y])) for r in rows if _finite(r.get(y)) and _finite(r.get(X))]
    if not pts:
        return np.zeros(0), np.zeros(0)
    x, v = np.array(pts).T
    if smooth > 1:
        c = np.cumsum(np.concatenate([[0.0], v]))
        lo = np.maximum(np.arange(len(v)) + 1 - smooth, 0)
        v = (c[1:] - c[lo]) / (np.arange(len(v)) + 1 - lo)
    return x, v


def mean_curve(curves: list[tuple[np.ndarray, np.ndarray]]) -> dict:
    """Mean and std (over seeds, population std) on the union of the seeds' env-step points.

    A seed counts only inside its own range (linear interpolation, no extrapolation), so a seed that is
    behind (still running) drops out where it ends; ``n_seeds`` says how many seeds each point averages.
    """
    curves = [(x, y) for x, y in curves if len(x)]
    if not curves:
        return {"env_steps": [], "mean": [], "std": [], "n_seeds": []}
    grid = np.unique(np.concatenate([x for x, _ in curves]))
    on_grid = np.full((len(curves), len(grid)), np.nan)
    for i, (x, y) in enumerate(curves):
        inside = (grid >= x[0]) & (grid <= x[-1])
        on_grid[i, inside] = np.interp(grid[inside], x, y)
    n = np.isfinite(on_grid).sum(0)
    filled = np.where(np.isfinite(on_grid), on_grid, 0.0)
    mean = filled.sum(0) / n
    std = np.sqrt(np.where(np.isfinite(on_grid), (on_grid - mean) ** 2, 0.0).sum(0) / n)
    return {"env_steps": grid.tolist(), "mean": mean.tolist(), "std": std.tolist(), "n_seeds": n.tolist()}


def final_value(rows: list[dict], last: int) -> float:
    """A seed's final sub-goals reached: the mean of its last ``last`` iterations that ended an episode."""
    ys = [float(r[Y]) for r in rows if _finite(r.get(Y))][-last:]
    return float(np.mean(ys)) if ys else math.nan


def steps_to_reach(curve: dict, k: float) -> float | None:
    """Environment steps at which the seed-mean curve first reaches ``k`` sub-goals; None when it never does."""
    for x, m in zip(curve["env_steps"], curve["mean"]):
        if m >= k - 1e-9:
            return float(x)
    return None


def mean_std(values) -> tuple[float, float]:
    """Mean and population std of the finite values (NaN, NaN when there are none)."""
    v = np.array([x for x in values if _finite(x)], dtype=float)
    return (float(v.mean()), float(v.std())) if len(v) else (math.nan, math.nan)


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(v)
