# Report table 2.
# One of a list of configs selected from this group: its content sits under its own name.
switch_bonus:
  name: switch_bonus
  scale: 2000.0
  stages: [goal]
