# Success-gated reset (sec. 3.2): on failure in S_i, back to s0 with probability p_init, else from a
# stored successful terminal state of S_{i-1}. Objects' initial poses: +-10 cm, +-0.1 rad.
name: success_gated
p_init: 0.9
capacity: 256
pos_noise: 0.10
rot_noise: 0.10
