"""The residual-RL environment (report sec. 3.2): motion prior, sub-goals, rewards, TorchRL EnvBase."""
