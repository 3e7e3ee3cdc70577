# Report table 2.
# One of a list of configs selected from this group: its content sits under its own name.
grasp:
  name: grasp
  scale: 2.0
  stages: [grasp_and_lift, goal]
  std: 0.05
