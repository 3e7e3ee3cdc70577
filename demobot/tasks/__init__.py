"""Task definitions (registry ``task``): robots, objects, segments and success tolerances of a task."""
