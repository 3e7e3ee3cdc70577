# Report table 2.
# One of a list of configs selected from this group: its content sits under its own name.
sync_bonus:
  name: sync_bonus
  scale: 2000.0
  stages: [goal]
