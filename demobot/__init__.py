"""DemoBot: one RGB-D video of a person doing a bimanual task -> a residual PPO policy for two
Franka Panda arms with Allegro hands (see README.md)."""

__version__ = "0.1.0"
