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

With ``min_iterations`` set, a decision also waits until that many iterations are pooled (after ``settle``).
At thousands of worlds ``min_attempts`` is met in one iteration, and while the worlds move in cohorts one
iteration's rate is one cohort's: after session 32's warm start the single-iteration goal rate swung between
0.0 and 1.0 for ~60 iterations and took ~120 to come within 0.1 of the 22-iteration pooled rate, and four
promotions (1.26 -> 0.82 cm) came on single iterations of 0.71-0.80 while the pooled rate was 0.56-0.63, at
which the policy then held 0.82 cm for 170 iterations. 1 (the default): each decision as soon as
``min_attempts`` ended.

``hold(n)`` skips the next n updates whatever ``settle`` is: the trainer calls it after a warm start
(``train.warm_start_hold``). Fresh worlds all start at s0 and move in lockstep, so for tens of iterations each
iteration's ended segments are one cohort: the first 59 goal segments to end after session 32's warm start were
all drops (rate 0.0), the next iteration's 21,019 were completions (0.998). On such single-iteration rates
the carried 1.13-cm goal threshold was demoted three times to 1.55 cm in 28 iterations and took 69 iterations
to come back (docs/results/gpu_session32/).

With ``segments`` set (segment labels, e.g. ``[reach_handle]``), the threshold applies in those segments alone
and is judged on their own completions (``segment/<label>_success_rate`` and ``_attempts``); every other segment
keeps the env's value (``env.delta_reach``, ...). Its ``thresholds()`` key is ``<threshold>@<label>``
(``demobot/envs/subgoals.py: per_world_thresholds``). Async's two reaches share the reach's stage: its base's reach
meets 1 cm and 15 deg, its handle's reach had never been met in 814 GPU iterations (the palm a median 62 mm off),
and a curriculum on both loosened the base's reach too, whose lift then failed (docs/results/gpu_session39/).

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
                 demote_at: float | None = None, settle: int = 0, min_iterations: int = 1,
                 segments: list[str] | None = None):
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
        if min_iterations < 1:
            raise ValueError(f"{type(self).__name__}: need min_iterations >= 1, got {min_iterations}")
        self.min_iterations = int(min_iterations)
        self.attempts_key = metric.removesuffix("success_rate") + "attempts"  # reach_success_rate -> reach_attempts
        if segments is not None and (isinstance(segments, str) or not segments):
            raise ValueError(f"{type(self).__name__}: segments must be a non-empty list of segment labels, got {segments!r}")
        self.segments = None if segments is None else [str(lb) for lb in segments]
        self.delta = float(start)
        self.pool_ok, self.pool_n = 0.0, 0.0  # segments completed / ended since the last decision
        self.pool_iters = 0  # iterations pooled since the last decision

    def update(self, stats: dict) -> None:
        if self.wait > 0:  # settling after a change: these iterations' segments mostly began under the old level
            self.wait -= 1
            return
        rate, n = self._rate(stats)
        self.pool_iters += 1
        if n is None:  # stats without attempt counts: each iteration's rate weighs the same
            self.pool_ok, self.pool_n = self.pool_ok + rate, self.pool_n + 1.0
        else:
            self.pool_ok, self.pool_n = self.pool_ok + rate * float(n), self.pool_n + float(n)
        if (n is not None and self.pool_n < self.min_attempts) or self.pool_iters < self.min_iterations:
            return
        pooled, before = self.pool_ok / self.pool_n, self.delta
        if pooled >= self.promote_at:
            self.delta = max(self.end, self.delta * self.factor)
        elif self.demote_at is not None and pooled < self.demote_at:
            self.delta = min(self.start, self.delta / self.factor)
        self.pool_ok, self.pool_n, self.pool_iters = 0.0, 0.0, 0
        if self.delta != before:
            self.wait = self.settle

    def _rate(self, stats: dict) -> tuple[float, float | None]:
        """(success rate, attempts or None) this iteration: the metric's, or pooled over ``segments``' own."""
        if self.segments is None:
            return float(stats.get(self.metric, 0.0)), stats.get(self.attempts_key)
        n = [float(stats.get(f"segment/{lb}_attempts", 0.0)) for lb in self.segments]
        ok = sum(float(stats.get(f"segment/{lb}_success_rate", 0.0)) * k for lb, k in zip(self.segments, n))
        return (ok / sum(n) if sum(n) else 0.0), sum(n)

    def hold(self, iterations: int) -> None:
        self.wait = max(self.wait, int(iterations))
        self.pool_ok, self.pool_n, self.pool_iters = 0.0, 0.0, 0

    def finish(self) -> None:
        self.delta = float(self.end)

    def thresholds(self) -> dict:
        if self.segments is not None:
            return {f"{self.threshold}@{lb}": self.delta for lb in self.segments}
        return {self.threshold: self.delta}

    def state_dict(self) -> dict:
        return {"delta": self.delta, "pool_ok": self.pool_ok, "pool_n": self.pool_n, "wait": self.wait,
                "pool_iters": self.pool_iters}

    def load_state_dict(self, state: dict) -> None:
        self.delta = float(state["delta"])
        self.pool_ok, self.pool_n = float(state.get("pool_ok", 0.0)), float(state.get("pool_n", 0.0))
        self.pool_iters = int(state.get("pool_iters", 0))
        # a checkpoint from before settle existed: 0; not capped at settle, a resume inside a hold() goes on with it
        self.wait = int(state.get("wait", 0))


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
