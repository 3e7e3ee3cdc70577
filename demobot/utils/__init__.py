"""Small shared helpers (rotations, atomic file writes, seeding)."""
