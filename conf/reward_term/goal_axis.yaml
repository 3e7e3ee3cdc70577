# goal_relative on the peg's upper keypoint (not in the report): with the lower end centred, its offset across the
# sub-goal's axis is the peg's tilt against the hole, 10 cm * sin(tilt) for sync's peg. goal_relative (the end alone)
# brought sync's 9,567 to a median 0.2 mm of the hole's axis at the top face, 56 of 59 trials under the 1 mm of
# clearance, but tilted 22.7 deg there (quartiles 19-24), and none went in: the end got 13 mm into the 39-mm hole
# (docs/results/gpu_session35/). +reward_term=[...,goal_relative,goal_axis] adds it beside goal_relative.
# One of a list of configs selected from this group: its content sits under its own name.
goal_axis:
  name: goal_relative
  scale: 5.0
  stages: [goal]
  # 1 - tanh(d / 0.03) on sync's 10-cm peg: 0.14 at 22.7 deg (d 39 mm), 0.48 at 10 deg, 0.88 at 2 deg. Its slope at
  # 9,567's 22.7 deg is 0.014 per deg, twice std 0.02's (0.007; 0.04 at 10 deg for both); goal_relative's 0.01 is
  # flat there (1e-4 per deg)
  std: 0.03
  lateral: true
  keypoints: [2]
