# delta_goal in the insert segment alone, beside goal_threshold on the others (the same rule,
# demobot/curricula/threshold_anneal.py, with segments=[insert]). Why: one goal_threshold pools the carry's, the
# align's and the insert's completions. single_one_step on rigid objects (GPU, session 41) completed its carry and
# align in ~0.98 of their attempts at 0.82 cm and its insert in none of ~600 per iteration (the peg on the hole's
# mouth, ~45 mm from its goal): pooled 0.64, between demote_at 0.2 and promote_at 0.7, the threshold never moved
# in 174 iterations. Here the insert starts at 5 cm (the peg on the mouth meets it) and tightens only as the peg
# goes in; the other goal segments keep goal_threshold's (or env.delta_goal). For a task with an insert segment.
# One of a list of configs selected from this group: its content sits under its own name.
insert_threshold:
  name: goal_threshold
  segments: [insert]
  start: 0.05     # the peg resting on the hole's mouth: its keypoints ~45 mm from the goal's (single_one_step)
  end: 0.002      # the precision the eval asks for (eval.thresholds=final)
  factor: 0.8
  promote_at: 0.7
  demote_at: 0.2   # back toward start when the insert stops succeeding at a level
  metric: goal_success_rate   # unused with segments: the insert's own segment/insert_success_rate decides
  min_attempts: 20
  min_iterations: 11  # a segment's timeout in iterations at 16,384 worlds (see goal_threshold.yaml)
  settle: 11
