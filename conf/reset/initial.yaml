# Always reset to s0 (ablation no_reset). Objects' initial poses: +-10 cm, +-0.1 rad.
name: initial
pos_noise: 0.10
rot_noise: 0.10
