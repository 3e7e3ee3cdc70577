# @package _global_
# "w/o temporal segment": one monolithic trajectory indexed by global time.
method:
  temporal_segments: false
