# mujoco_warp on a CUDA machine, else CPU MuJoCo (demobot/sim/factory.py).
name: auto
num_worlds: ${scene_check.num_worlds}
nconmax: 64        # contacts per world (mujoco_warp)
njmax: 256         # constraint rows per world (mujoco_warp)
