# Report table 2.
# One of a list of configs selected from this group: its content sits under its own name.
reach_bonus:
  name: reach_bonus
  scale: 50.0
  stages: [reach]
  threshold: 0.05
