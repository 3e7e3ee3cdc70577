# r_goal with a wider length scale (not in the report): 1 - tanh(d_goal / 0.4) still has a slope 40 cm from the
# goal, where table 2's 0.1 is flat (3e-4 at 45 cm). For a policy whose object sits far off its goal (sync's peg,
# docs/results/sync_align_session27): +reward_term=goal_coarse adds it beside the report's goal term.
# One of a list of configs selected from this group: its content sits under its own name.
goal_coarse:
  name: goal
  scale: 5.0
  stages: [goal]
  std: 0.4
