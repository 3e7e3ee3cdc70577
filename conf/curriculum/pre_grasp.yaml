# Hold the acting hand open during reach segments (sec. 3.2); ablation no_pregrasp removes it.
# One of a list of configs selected from this group: its content sits under its own name.
pre_grasp:
  name: pre_grasp
