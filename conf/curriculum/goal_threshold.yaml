# Anneal delta_goal from coarse to millimetre level as the success rate rises (sec. 3.2).
# One of a list of configs selected from this group: its content sits under its own name.
goal_threshold:
  name: goal_threshold
  start: 0.15   # 5 cm until session 21: not even the prior's arms complete sync's align there (docs/results/sync_align_session21)
  end: 0.002
  factor: 0.8
  promote_at: 0.8
  metric: goal_success_rate   # per iteration: goal segments completed / attempted (demobot/envs)
  min_attempts: 20   # pool iterations until this many segments ended before deciding
  demote_at: null     # loosen by 1/factor (to start at most) when the pooled rate falls below this; null: only tighten (the report's)
  min_iterations: 1   # also pool at least this many iterations per decision (sync at 16,384 worlds: 11, docs/results/gpu_session32)
  settle: 0   # iterations not pooled after each change (>= a segment's timeout in iterations; sync's goal: 11); 0: the report's
  segments: null  # segment labels (e.g. [reach_handle]): the threshold applies and is judged there alone, the rest keep env's (threshold_anneal.py)
