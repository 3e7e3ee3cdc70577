# Report table 2.
# One of a list of configs selected from this group: its content sits under its own name.
reach:
  name: reach
  scale: 1.0
  stages: [reach, grasp_and_lift, goal]
  std: 0.3
