# delta_goal in the align segment alone (goal_threshold's rule, demobot/curricula/threshold_anneal.py, with
# segments=[align]), for a task whose goal segments each want their own threshold: beside
# goal_threshold with segments=[carry] and insert_threshold, each judged on its own segment's completions.
# Why: one threshold over several goal segments is judged on their pooled rate. single_one_step on rigid
# objects (CPU, docs/results/single_insert_session42/) tightened it to 4.2 mm on the carry's completions, the
# align then completed 0 of ~130 an iteration for 340 iterations and the pool (the carry's ~0.5) sat between
# demote_at 0.2 and promote_at 0.7, so it never loosened; no align, no insert.
# One of a list of configs selected from this group: its content sits under its own name.
align_threshold:
  name: goal_threshold
  segments: [align]
  start: 0.02     # the peg held above the hole: single_one_step's 526 meets 2 cm in most of its aligns
  end: 0.002      # the precision the eval asks for (eval.thresholds=final)
  factor: 0.8
  promote_at: 0.7
  demote_at: 0.2
  metric: goal_success_rate   # unused with segments: segment/align_success_rate decides
  min_attempts: 20
  min_iterations: 11  # a segment's timeout in iterations at 16,384 worlds (see goal_threshold.yaml)
  settle: 11
