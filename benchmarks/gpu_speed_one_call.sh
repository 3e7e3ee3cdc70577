#!/usr/bin/env bash
# Issue 2's physics rows and issue 6's throughput rows in one short device call (for a session left with
# device time for one call after staging). Runs ON the GPU machine from the project root, right after
# `bash .whl/s2/install.sh`; carried in: .whl/s3, .bench (scenes, processed sync demo, Warp cache).
# PRIM_S / PRIM_SMALL_S / PPO_S / TRAIN_S bound each part (0 skips it); results under $OUT/prim, $OUT/train and $OUT/ppo (json + md / txt).
set -uo pipefail
source benchmarks/gpu_common.sh
prepare_gpu_run "${OUT:-/tmp/out}"
[ "${PRIM_S:-90}" -gt 0 ] && physics_rows "${PRIM_S:-90}" "${PRIM_WORLDS:-16384,32768,65536}"  # PRIM_S=0: small rows only
# the buffers at about twice the measured peaks (sync 15 contacts / 60 rows, docs/results/contact_peaks/)
# against the defaults' 64 / 256, for issue 6's "buffers sized from measured peaks"
[ "${PRIM_SMALL_S:-60}" -gt 0 ] && physics_rows "${PRIM_SMALL_S:-60}" "${PRIM_SMALL_WORLDS:-65536}" prim_small --nconmax 32 --njmax 128
# where the PPO update's time goes (synthetic rollouts, no env; ~1 min): the update was 70 % of a training
# iteration in session 9
[ "${PPO_S:-90}" -gt 0 ] && timeout "${PPO_S:-90}" python3 benchmarks/ppo_update_profile.py --worlds "${PPO_WORLDS:-4096,16384}" --profile \
  --out "${OUT:-/tmp/out}/ppo" 2>&1 | grep -v USDT | tail -5
# the environment and training: eager, the PPO minibatch step graphed (ENV_GRAPH=1: the env step too; it
# segfaulted in session 11, benchmarks/gpu_env_graph_check.sh), then graphed + fused Adam + TF32; the CPU
# backend on this machine for the ratio (CPU_WORLDS=0 skips it)
env_graph=(); [ "${ENV_GRAPH:-0}" = 1 ] && env_graph=(--cuda-graph)
# WARM=<policy.pt> DRIVE_STEPS=K [EXTRA="<the run's overrides>"]: every row from that policy, after K control
# steps of it, so the rows time the states training steps (contact-rich) rather than s0
driven=(); [ -n "${WARM:-}" ] && driven=(--warm-start "$WARM" --drive-steps "${DRIVE_STEPS:-300}" --overrides "${EXTRA:-}")
[ "${TRAIN_S:-240}" -gt 0 ] && timeout "${TRAIN_S:-240}" python3 benchmarks/train_throughput.py --scene .bench/train_sync_scene.pkl \
  --processed .bench/processed_sync --worlds "${TRAIN_WORLDS:-4096,16384}" "${env_graph[@]}" --ppo-graph --fast \
  --cpu-worlds "${CPU_WORLDS:-64}" "${driven[@]}" \
  --out "${OUT:-/tmp/out}/train${WARM:+_driven}" 2>&1 | tail -20
