#!/bin/bash
# single_one_step from 526 (GPU session 41), rigid objects, goal carried, the centring terms (goal_relative at std 3 cm,
# goal_axis), and a threshold per goal segment: goal_threshold on the carry alone, align_threshold, insert_threshold
cd "$(dirname "$0")/../../.."
export MUJOCO_GL=egl OMP_NUM_THREADS=1
python -m demobot +task=single_one_step sim=mujoco sim.nthread=1 scene_file=.bench/train_single_one_step_rigid_scene.pkl \
  train.processed=.bench/processed_single_one_step_smooth stage=train train.num_envs=128 train.iterations=100000 \
  train.checkpoint_every=25 train.keep_checkpoints=2 train.export=false train.warm_start=.bench/p_single_rigid526.pt \
  'plugins.modules=[plugins.lift_progress]' '+reward_term=[lift_progress,goal_coarse,goal_relative,goal_axis]' \
  reward_term.goal_relative.std=0.03 reward_term.lift_progress.height=0.05 \
  env.lift_hold_s=0.25 ppo.bound_loss_coef=0.5 '+curriculum=[reach_rot_threshold,align_threshold,insert_threshold]' \
  env.hold_squeeze=0.3 'curriculum.goal_threshold.segments=[carry]' \
  curriculum.goal_threshold.demote_at=0.2 curriculum.goal_threshold.promote_at=0.7 curriculum.goal_threshold.settle=11 \
  curriculum.goal_threshold.min_iterations=11 train.time_limit_s=${T:-3600} hydra.run.dir=/tmp/ab5/$1 env.assembly_goal=hole "${@:2}"
