# Report table 2.
# One of a list of configs selected from this group: its content sits under its own name.
goal:
  name: goal
  scale: 15.0
  stages: [goal]
  std: 0.1
