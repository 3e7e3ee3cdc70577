# MuJoCo Warp: all worlds in one GPU model; CUDA graph capture on a GPU, Warp's CPU kernels otherwise.
name: mujoco_warp
num_worlds: ${scene_check.num_worlds}
nconmax: 64        # contacts per world; overflowing worlds are flagged by sim.overflow()
njmax: 256         # constraint rows per world
graph: true
