#!/usr/bin/env bash
# Issue 2's physics rows and issue 6's throughput rows in one short device call (for a session left with
# device time for one call after staging). Runs ON the GPU machine from the project root, right after
# `bash .whl/s2/install.sh`; carried in: .whl/s3, .bench (scenes, processed sync demo, Warp cache).
# PRIM_S / TRAIN_S bound each part; results under $OUT/prim and $OUT/train (json + md each).
set -uo pipefail
source benchmarks/gpu_common.sh
python3 -m pip install -q --no-index --no-deps --target /tmp/site .whl/s3/*.whl
mkdir -p "${OUT:-/tmp/out}"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv > "${OUT:-/tmp/out}/card.txt"
git log -1 --format='%H %cd' > "${OUT:-/tmp/out}/commit.txt" 2>/dev/null || true
restore_warp_cache
# physics only, primitive-collider sync scene: mujoco_warp against one CPU MuJoCo thread of this machine (always measured)
timeout "${PRIM_S:-90}" python3 benchmarks/sim_throughput.py --scene .bench/sync_scene.pkl --backends mujoco_warp \
  --worlds "${PRIM_WORLDS:-16384,32768,65536}" --seconds 2 --out "${OUT:-/tmp/out}/prim" 2>&1 | tail -12
# the environment and training: eager vs CUDA graph, and the CPU backend on this machine for the ratio
timeout "${TRAIN_S:-240}" python3 benchmarks/train_throughput.py --scene .bench/train_sync_scene.pkl \
  --processed .bench/processed_sync --worlds "${TRAIN_WORLDS:-4096,16384}" --cuda-graph --cpu-worlds 64 \
  --out "${OUT:-/tmp/out}/train" 2>&1 | tail -20
