# @package _global_
# The full method: motion prior + residual clip + pre-grasp curriculum + temporal segments +
# success-gated resets. Holds no overrides; the primary config is the full method.
