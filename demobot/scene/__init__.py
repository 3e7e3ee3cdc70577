"""MuJoCo scenes built with MjSpec: robots from example-robot-data, a table, generated task objects."""
