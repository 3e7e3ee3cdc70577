# Both arms solved together per frame, kept clear of the table and of each other (demobot/retarget/arm_collision.py).
# Same palm-pose task and tolerances as dls; the pipeline calls its solve_scene with the MuJoCo scene.
name: dls_collision
damping: 1.0e-4
posture_weight: 0.1       # gain of the pull towards home, in the exact null space of the tasks
max_iters: 100            # per solve (a frame runs a pose solve and one or two collision solves)
tol_pos: 1.0e-3           # m: a frame is reachable when the palm is within this of its target
tol_rot: 5.0e-3           # rad
max_step: 0.2             # rad, longest joint step per iteration
first_frame_seeds: 24     # seeded pose solutions for frame 0; the one nearest home wins
restarts: 6               # seeded restarts for a frame whose warm start does not converge
seed_spread: 0.8          # rad, std of the seeds around home (frame 0) or the previous frame (recovery)
max_frame_step: 0.3       # rad, most any arm joint may move between two frames (no branch flips)
clearance: 0.005          # m kept between a robot collider and the table or the other robot
activation: 0.04          # m: pairs nearer than this are watched (and their rows added when the step would breach)
collision_weight: 10.0    # weight of a clearance violation (m) against the pose error: 1 cm costs as 10 cm would
continuity_weight: 0.01   # between two compromises of a trade-off frame, prefer the one nearer the previous frame
seed: 0
