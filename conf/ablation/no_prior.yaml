# @package _global_
# "w/o motion prior": RL from scratch around a fixed home pose (a_demo dropped).
method:
  motion_prior: false
