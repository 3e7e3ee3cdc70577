# @package _global_
# "w/o pre grasp": the hand is not held open during reach segments.
defaults:
  - override /curriculum: [goal_threshold]
