# @package _global_
# Baseline "motion prior only" (report table 3): no training; eval replays the prior with Delta_a = 0.
train:
  enabled: false
