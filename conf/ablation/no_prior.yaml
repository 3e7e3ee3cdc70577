# @package _global_
# "w/o motion prior": RL from scratch around a fixed home pose (a_demo dropped). The residual clip,
# a neighbourhood of the prior, goes with it; this is the same run as the rl_only baseline.
method:
  motion_prior: false
  residual_clip: null
