# The peg scored against its sub-goal in the hole object's frame (not in the report): 1 - tanh(d / std) in the peg's
# pair of a task with an assembly (task.assembly: peg, hole), 0 for the other pairs. The goal terms score each object
# against its own goal; the insertion needs the two parts' relative pose: sync's 9,182 policy ends the pre-insert at
# 1 cm with the peg 5.5 mm off the hole's axis (1 mm clearance) and comes down on the rim for the whole insert
# (docs/results/gpu_session32/). +reward_term=goal_relative adds it beside the goal terms.
# One of a list of configs selected from this group: its content sits under its own name.
goal_relative:
  name: goal_relative
  scale: 5.0
  stages: [goal]
  std: 0.01   # 1 - tanh(d / 0.01): 0.90 at 1 mm, 0.54 at 5 mm, 0.24 at 1 cm: a slope at the clearance's millimetres
  # only the offset across the peg's axis at the sub-goal: above the hole the insert's goal is ~4 cm further down the
  # axis, and the full distance (lateral: false) saturates the tanh there whatever the centring (its mean over
  # 9,182's and 8,762's inserts: 0.000 for both, docs/results/gpu_session32/insert_worlds.py)
  lateral: true
  # of the peg's lower end only (sync's and async's peg keypoint 0): averaged over all three keypoints the offset is
  # mostly the tilt the rim presses the peg to (20-25 deg)
  keypoints: [0]
