# @package _global_
# "w/o reset": always reset to the initial state s0 (the plain reset plug-in).
defaults:
  - override /reset: initial
