"""``curriculum=goal_threshold``: anneal delta_goal from coarse to millimetre level as success rises.

Each time the iteration's success rate on goal segments (``metric``: completed / attempted) reaches ``promote_at``, delta_goal shrinks by ``factor``
until it reaches ``end``; this bridges early exploration and the precise final insertion (sec. 3.2).
"""
from demobot.curricula.base import Curriculum
from demobot.curricula.registry import CURRICULUM


@CURRICULUM.register("goal_threshold")
class GoalThreshold(Curriculum):
    def __init__(self, start: float = 0.05, end: float = 0.002, factor: float = 0.8, promote_at: float = 0.8,
                 metric: str = "goal_success_rate"):
        if not (0 < end <= start and 0 < factor < 1):
            raise ValueError(f"goal_threshold: need 0 < end <= start and 0 < factor < 1, got {start}, {end}, {factor}")
        self.start, self.end, self.factor, self.promote_at, self.metric = start, end, factor, promote_at, metric
        self.delta = float(start)

    def update(self, stats: dict) -> None:
        if stats.get(self.metric, 0.0) >= self.promote_at:
            self.delta = max(self.end, self.delta * self.factor)

    def thresholds(self) -> dict:
        return {"delta_goal": self.delta}

    def state_dict(self) -> dict:
        return {"delta": self.delta}

    def load_state_dict(self, state: dict) -> None:
        self.delta = float(state["delta"])
