# goal_relative on the peg's lower end, its full offset (not in the report): how far it still is from its sub-goal
# *in the hole's frame*, so going deeper into the hole pays and lowering the hole to meet a stuck peg does not.
# Sync's 10,504 takes the peg's end 20-28 mm into the 39-mm hole and stops there, upright within 2-6 deg (not bound:
# 22 mm in at 2 deg a 24-mm peg clears the 26-mm opening), while the base sinks ~20 mm below its goal in the left
# hand; the absolute goal terms pay the peg's height whether it goes into the hole or the hole comes down to it
# (docs/results/gpu_session37/).
# One of a list of configs selected from this group: its content sits under its own name.
goal_depth:
  name: goal_relative
  scale: 5.0
  stages: [goal]
  # 1 - tanh(d / 0.03): 0.42 at 20 mm short, 0.68 at 10 mm, 0.97 at 1 mm; goal_relative's 0.01 (lateral) saturates
  # at 2 cm (0.04), where the pegs stop
  std: 0.03
  lateral: false
  keypoints: [0]
