#!/usr/bin/env bash
# Issue 2's physics rows and issue 4's few-minute sync training against the prior's replay, in one device
# call (for a session left with device time for one call after staging). Runs ON the GPU machine from the
# project root, right after `bash .whl/s2/install.sh`; carried in: .whl/s3, .bench (scenes, processed sync
# demo, Warp cache). Results: $OUT/prim (physics json + md), $OUT/runs_phase1.tgz (gpu_train_sync.sh's).
set -uo pipefail
source benchmarks/gpu_common.sh
python3 -m pip install -q --no-index --no-deps --target /tmp/site .whl/s3/*.whl
mkdir -p "${OUT:-/tmp/out}"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv > "${OUT:-/tmp/out}/card.txt"
git log -1 --format='%H %cd' > "${OUT:-/tmp/out}/commit.txt" 2>/dev/null || true
restore_warp_cache
t0=$(date +%s)
# physics only, primitive-collider sync scene: mujoco_warp against one CPU MuJoCo thread of this machine
timeout "${PRIM_S:-150}" python3 benchmarks/sim_throughput.py --scene .bench/sync_scene.pkl --backends mujoco_warp \
  --worlds "${PRIM_WORLDS:-16384,32768,65536}" --seconds 2 --out "${OUT:-/tmp/out}/prim" 2>&1 | tail -12
echo "physics rows: $(( $(date +%s) - t0 )) s"
# residual PPO on sync for TRAIN_S s at N worlds, evaluated at final and trained thresholds; prior_only beside it
PHASE=1 N="${N:-4096}" TRAIN_S="${TRAIN_S:-240}" EPISODES="${EPISODES:-256}" bash benchmarks/gpu_train_sync.sh
echo "total: $(( $(date +%s) - t0 )) s"
