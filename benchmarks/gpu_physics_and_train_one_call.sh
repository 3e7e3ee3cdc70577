#!/usr/bin/env bash
# Issue 2's physics rows and issue 4's few-minute sync training against the prior's replay, in one device
# call (for a session left with device time for one call after staging). Runs ON the GPU machine from the
# project root, right after `bash .whl/s2/install.sh`; carried in: .whl/s3, .bench (scenes, processed sync
# demo, Warp cache). Results: $OUT/prim (physics json + md), $OUT/runs_phase1.tgz (gpu_train_sync.sh's).
set -uo pipefail
source benchmarks/gpu_common.sh
prepare_gpu_run "${OUT:-/tmp/out}"
t0=$(date +%s)
physics_rows "${PRIM_S:-150}" "${PRIM_WORLDS:-16384,32768,65536}"
echo "physics rows: $(( $(date +%s) - t0 )) s"
# residual PPO on sync for TRAIN_S s at N worlds, evaluated at final and trained thresholds; prior_only beside it
PHASE=1 N="${N:-4096}" TRAIN_S="${TRAIN_S:-240}" EPISODES="${EPISODES:-256}" bash benchmarks/gpu_train_sync.sh
echo "total: $(( $(date +%s) - t0 )) s"
