# Report table 2.
# One of a list of configs selected from this group: its content sits under its own name.
lift_bonus:
  name: lift_bonus
  scale: 100.0
  stages: [grasp_and_lift]
  threshold: 0.05
