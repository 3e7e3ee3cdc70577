# Report algorithm 1: split the full-body trajectory at the annotated keyframes; each segment's
# sub-goal is the objects' pose at its closing keyframe.
name: keyframe
