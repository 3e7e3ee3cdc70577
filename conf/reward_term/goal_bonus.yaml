# Report table 2.
# One of a list of configs selected from this group: its content sits under its own name.
goal_bonus:
  name: goal_bonus
  scale: 1000.0
  stages: [goal]
  threshold: 0.02
