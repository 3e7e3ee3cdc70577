# Anneal delta_reach_rot (the palm's turn from the demo's at the reach keyframe) from 0.8 rad (46 deg) to
# 0.26 rad (15 deg) as reaching gets reliable (demobot/curricula/threshold_anneal.py; the same rule as
# goal_threshold). For a policy that learnt the reach by the palm's position alone (env.delta_reach_rot=null).
# One of a list of configs selected from this group: its content sits under its own name.
reach_rot_threshold:
  name: reach_rot_threshold
  start: 0.8
  end: 0.26     # = env.delta_reach_rot's default: the precision eval asks for
  factor: 0.8
  promote_at: 0.8
  metric: reach_success_rate   # per iteration: reach segments completed / attempted (demobot/envs)
  min_attempts: 20   # pool iterations until this many segments ended before deciding
  min_iterations: 1   # also pool at least this many iterations per decision (see goal_threshold.yaml)
  settle: 0   # iterations not pooled after each change (>= a segment's timeout in iterations; sync's goal: 11); 0: the report's
  segments: null  # segment labels (e.g. [reach_handle]): the threshold applies and is judged there alone, the rest keep env's (threshold_anneal.py)
