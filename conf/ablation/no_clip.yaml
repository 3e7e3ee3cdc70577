# @package _global_
# "w/o residual clip": the residual action is not clipped to +-0.25 rad.
method:
  residual_clip: null
