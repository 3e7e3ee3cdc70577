"""Reward terms (registry ``reward_term``): the report's table 2, one small class per row."""
