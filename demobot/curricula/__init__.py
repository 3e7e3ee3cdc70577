"""Curricula (registry ``curriculum``): goal-threshold annealing and the pre-grasp hand freeze."""
