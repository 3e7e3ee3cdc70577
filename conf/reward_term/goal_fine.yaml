# r_goal with a narrower length scale (not in the report): 1 - tanh(d_goal / 0.01) rises 0.24 -> 0.80 from 1 cm to
# 2 mm, where table 2's 0.1 rises 0.10 -> 0.02 short of its top: a slope at the millimetres the goal curriculum's
# last levels ask for (sync at 1.5 cm, docs/results/gpu_session29). +reward_term=goal_fine adds it beside the
# report's goal term.
# One of a list of configs selected from this group: its content sits under its own name.
goal_fine:
  name: goal
  scale: 5.0
  stages: [goal]
  std: 0.01
