# @package _global_
# Baseline "RL only" (report table 3) = learning from scratch: a_demo is the fixed home pose and the
# action is not clipped to a neighbourhood of it (a clip only makes sense around a prior).
method:
  motion_prior: false
  residual_clip: null
