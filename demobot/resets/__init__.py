"""Reset strategies (registry ``reset``): where a world starts its next episode."""
