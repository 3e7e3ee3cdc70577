#!/bin/bash
# Sync's 11,269 (git show e0601b0:docs/results/gpu_session37/sync_policy_cpu_11269.pt > .bench/p11269.pt) evaluated on
# CPU MuJoCo, 32 randomized trials at its trained thresholds, on the staged scene and on rigid objects
# (.bench/train_sync_rigid_scene.pkl, scripts/stage_gpu.sh): eval_11269_soft.md, eval_11269_rigid.md (from /tmp/ev_sync_*).
cd "$(dirname "$0")/../../../.."; export MUJOCO_GL=egl OMP_NUM_THREADS=1; mkdir -p /tmp/logs
for side in soft rigid; do
  sc=.bench/train_sync_scene.pkl; [ $side = rigid ] && sc=.bench/train_sync_rigid_scene.pkl
  python -m demobot +task=sync stage=eval sim=mujoco sim.nthread=1 scene_file=$sc train.processed=.bench/processed_sync_smooth \
    eval.checkpoint=.bench/p11269.pt eval.episodes=32 eval.thresholds=trained eval.video=false +curriculum=reach_rot_threshold env.lift_hold_s=0.25 env.hold_squeeze=0.3 'plugins.modules=[plugins.lift_progress]' env.goal_hold_s=0.1 env.switch_blend_s=0.3 'env.switch_blend_into=[insert]' \
    hydra.run.dir=/tmp/ev_sync_$side > /tmp/logs/ev_sync_$side.log 2>&1
done
