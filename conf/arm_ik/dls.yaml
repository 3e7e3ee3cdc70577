# Damped least-squares IK with pinocchio: joint limits, a posture term towards the home pose.
name: dls
damping: 1.0e-3
posture_weight: 0.1    # gain of the null-space pull towards the home posture
max_iters: 100
tol_pos: 1.0e-4     # m
tol_rot: 1.0e-3     # rad
