# CPU MuJoCo: one MjData per world, stepped by a thread pool (nthread 0 = one per core).
name: mujoco
num_worlds: ${scene_check.num_worlds}
nthread: 0
