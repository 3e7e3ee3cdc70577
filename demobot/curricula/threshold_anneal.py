"""Threshold annealing (sec. 3.2): a sub-goal threshold from coarse to fine as its stage's success rises.

Each time the success rate on the stage's segments (``metric``: completed / attempted) reaches ``promote_at``,
the threshold shrinks by ``factor`` until it reaches ``end``. The rate is pooled over iterations until at least
``min_attempts`` segments ended (the stats' ``<stage>_attempts``): with a few CPU worlds an iteration ends a
handful of segments, and 1 of 1 would promote on luck; at thousands of worlds every iteration decides. Two
entries use it:

- ``curriculum=goal_threshold``: delta_goal, 15 cm to millimetre level (the report's curriculum; it gives no
  start); it bridges early exploration and the precise final insertion. It started at 5 cm until session 21,
  where sync's align was never completed in ~10,000 segments: with the prior's own arms the best align of 23
  comes to 5.4 cm, the median 9.9 (docs/results/sync_align_session21/).
- ``curriculum=reach_threshold``: delta_reach, 5 cm to 1 cm around the reach target. The palm has to be
  within 1 cm of the demo's grasp before the grasp segment starts; from randomized object poses that is
  rarely met by exploration alone (sync: both palms at once), so the reach bonus and the segment switch
  first come at 5 cm and tighten as reaching gets reliable (docs/results/learning_log.md, session 8).
- ``curriculum=reach_rot_threshold``: delta_reach_rot, 0.8 rad to 0.26 (46 deg to 15 deg) between the palm's
  orientation and the demo's at the reach keyframe. A policy that learnt the reach by the palm's position
  alone (run S: 31 deg off at the median) completed none of 1,032 reach segments at 0.26 (154 iterations, session 23);
  the bonus first comes at the orientations it has and tightens as reaching gets reliable.

With ``demote_at`` set, the threshold also loosens by ``1 / factor`` (back up to ``start`` at most) each time
the pooled rate falls below it: it then tracks the frontier of what the policy completes, instead of jumping
past it on a run of successes at a loose start and staying there. Sync's align, re-opened at 50 cm for a policy
whose peg stalled 36-45 cm off (session 28), completed 246 of 251 segments in the first iterations, tightened
0.5 -> 0.4 -> 0.32 in two decisions and then completed none (docs/results/sync_align_session28/). Off
(``None``) by default: the report's anneal only tightens.

With ``settle`` set, the ``settle`` iterations after each change are not pooled. Right after a change the
segments that end are biased: one that completes ends when it does, one that fails only at its timeout (2x the
demo segment's duration + 1 s), so the first iterations after a tightening count the fast completions and the
failures arrive later. At 16,384 worlds, where every iteration decides, that made a limit cycle: sync's goal
threshold tightened 1.25 -> 0.74 cm in five consecutive iterations on rates of 0.77-0.92, the rate then fell to
0.13-0.25 as the timeouts came in, four demotions took it back to 1.25 cm, and again, 15 iterations a cycle
(promote_at 0.7, docs/results/gpu_session30/). ``settle`` >= a segment's timeout in iterations (sync's goal
segments: 5 s = 250 control steps = 11 iterations of 24 steps) judges each level on segments that ran under it
alone. 0 (the default): every iteration counts, the report's anneal.

Evaluation uses ``finish()``: the threshold at ``end``, the precision the task asks for, whatever training got to.
"""
from demobot.curricula.base import Curriculum
from demobot.curricula.registry import CURRICULUM


class ThresholdAnneal(Curriculum):
    threshold = ""  # the thresholds() key this entry controls (delta_reach, delta_reach_rot, delta_goal)
    # each entry's defaults for start, end and metric (a None argument takes them)
    default_start, default_end, default_metric = 0.0, 0.0, ""

    def __init__(self, start: float | None = None, end: float | None = None, factor: float = 0.8,
                 promote_at: float = 0.8, metric: str | None = None, min_attempts: int = 20,
                 demote_at: float | None = None, settle: int = 0):
        start = self.default_start if start is None else start
        end = self.default_end if end is None else end
        metric = self.default_metric if metric is None else metric
        if not (0 < end <= start and 0 < factor < 1):
            raise ValueError(f"{type(self).__name__}: need 0 < end <= start and 0 < factor < 1, "
                             f"got start={start}, end={end}, factor={factor}")
        if demote_at is not None and not 0 <= demote_at < promote_at:
            raise ValueError(f"{type(self).__name__}: need 0 <= demote_at < promote_at, got demote_at={demote_at}, "
                             f"promote_at={promote_at}")
        self.start, self.end, self.factor, self.promote_at, self.metric = start, end, factor, promote_at, metric
        self.demote_at = demote_at
        if settle < 0:
            raise ValueError(f"{type(self).__name__}: need settle >= 0 iterations, got {settle}")
        self.settle, self.wait = int(settle), 0  # wait: iterations still to drop since the last change
        self.min_attempts = int(min_attempts)
        self.attempts_key = metric.removesuffix("success_rate") + "attempts"  # reach_success_rate -> reach_attempts
        self.delta = float(start)
        self.pool_ok, self.pool_n = 0.0, 0.0  # segments completed / ended since the last decision

    def update(self, stats: dict) -> None:
        if self.wait > 0:  # settling after a change: these iterations' segments mostly began under the old level
            self.wait -= 1
            return
        rate, n = float(stats.get(self.metric, 0.0)), stats.get(self.attempts_key)
        if n is None:  # stats without attempt counts: this iteration's rate decides alone
            self.pool_ok, self.pool_n = rate, 1.0
        else:
            self.pool_ok, self.pool_n = self.pool_ok + rate * float(n), self.pool_n + float(n)
            if self.pool_n < self.min_attempts:
                return
        pooled, before = self.pool_ok / self.pool_n, self.delta
        if pooled >= self.promote_at:
            self.delta = max(self.end, self.delta * self.factor)
        elif self.demote_at is not None and pooled < self.demote_at:
            self.delta = min(self.start, self.delta / self.factor)
        self.pool_ok, self.pool_n = 0.0, 0.0
        if self.delta != before:
            self.wait = self.settle

    def finish(self) -> None:
        self.delta = float(self.end)

    def thresholds(self) -> dict:
        return {self.threshold: self.delta}

    def state_dict(self) -> dict:
        return {"delta": self.delta, "pool_ok": self.pool_ok, "pool_n": self.pool_n, "wait": self.wait}

    def load_state_dict(self, state: dict) -> None:
        self.delta = float(state["delta"])
        self.pool_ok, self.pool_n = float(state.get("pool_ok", 0.0)), float(state.get("pool_n", 0.0))
        self.wait = min(int(state.get("wait", 0)), self.settle)  # a checkpoint from before settle existed: 0


@CURRICULUM.register("goal_threshold")
class GoalThreshold(ThresholdAnneal):
    threshold = "delta_goal"
    default_start, default_end, default_metric = 0.15, 0.002, "goal_success_rate"


@CURRICULUM.register("reach_threshold")
class ReachThreshold(ThresholdAnneal):
    threshold = "delta_reach"
    default_start, default_end, default_metric = 0.05, 0.01, "reach_success_rate"


@CURRICULUM.register("reach_rot_threshold")
class ReachRotThreshold(ThresholdAnneal):
    threshold = "delta_reach_rot"
    default_start, default_end, default_metric = 0.8, 0.26, "reach_success_rate"
