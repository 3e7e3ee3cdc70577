# The peg's keypoints to their sub-goal in the hole object's frame (not in the report): 1 - tanh(d / std) in the
# peg's pair of a task with an assembly (task.assembly: peg, hole), 0 for the other pairs. The goal term scores
# each object against its own goal; the insertion needs the two parts' relative pose: sync's 9,182 policy ends
# the pre-insert at 1 cm with the peg 5.5 mm off the hole's axis (1 mm clearance) and sits on the rim for the
# whole insert (docs/results/gpu_session32/insert.py). +reward_term=goal_relative adds it beside the goal terms.
# One of a list of configs selected from this group: its content sits under its own name.
goal_relative:
  name: goal_relative
  scale: 5.0
  stages: [goal]
  std: 0.01   # 1 - tanh(d / 0.01): 0.90 at 1 mm, 0.24 at 1 cm: a slope at the clearance's millimetres
