# Damped least-squares IK with pinocchio: joint limits, a posture term towards the home pose.
name: dls
damping: 1.0e-3
posture_weight: 0.1    # gain of the null-space pull towards the home posture
max_iters: 200
tol_pos: 1.0e-3     # m: a frame is reachable when the palm is within this of its target
tol_rot: 5.0e-3     # rad
max_step: 0.2       # rad, longest joint step per iteration
restarts: 4         # seeded random starts tried when the warm start does not converge
