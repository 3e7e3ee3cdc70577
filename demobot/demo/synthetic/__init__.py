"""The synthetic demonstration: a person's two hands doing the task, rendered by MuJoCo, with ground truth."""
