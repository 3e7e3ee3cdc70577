"""Hand pose estimation: per-frame MANO parameters of both hands from the demo video."""
