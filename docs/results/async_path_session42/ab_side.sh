#!/bin/bash
# async from 1460 (GPU session 41) on CPU MuJoCo, 128 worlds, one core: $XA of docs/gpu.md with the handle's reach
# promoting at 0.3 (session 41's calls); $1 the side's name (/tmp/ab6/$1), the rest more overrides
cd "$(dirname "$0")/../../.."
export MUJOCO_GL=egl OMP_NUM_THREADS=1
python -m demobot +task=async sim=mujoco sim.nthread=1 scene_file=.bench/train_async_scene.pkl \
  train.processed=.bench/processed_async stage=train train.num_envs=128 train.iterations=100000 \
  train.checkpoint_every=25 train.keep_checkpoints=2 train.export=false train.warm_start=.bench/p_async1460.pt \
  curriculum.goal_threshold.settle=11 curriculum.goal_threshold.min_iterations=11 \
  env.finished_robot_residual=false env.waiting_robot_residual=false \
  '+curriculum=[reach_threshold,reach_rot_threshold]' 'curriculum.reach_threshold.segments=[reach_handle]' \
  'curriculum.reach_rot_threshold.segments=[reach_handle]' curriculum.reach_threshold.settle=11 \
  curriculum.reach_threshold.min_iterations=11 curriculum.reach_rot_threshold.settle=11 \
  curriculum.reach_rot_threshold.min_iterations=11 curriculum.reach_threshold.promote_at=0.3 \
  curriculum.reach_rot_threshold.promote_at=0.3 train.time_limit_s=${T:-3600} hydra.run.dir=/tmp/ab6/$1 "${@:2}"
