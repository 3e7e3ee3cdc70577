"""Residual PPO: policy, normaliser, training loop, checkpoints, metrics and export."""
