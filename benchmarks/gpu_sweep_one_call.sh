#!/usr/bin/env bash
# The sync sweep in two pieces within one 10-minute device call (for a session with device time for only
# one call after staging): PHASE=1 trains every job for TRAIN1_S seconds (no eval; PRIM=1 measures
# issue 2's physics rows first), then PHASE=2 resumes every job from its checkpoint for what is left of
# BUDGET_S minus EVAL_RESERVE_S, and evaluates. Same results as gpu_sweep_sync.sh ($OUT/sweep_phase*.tgz).
# Runs ON the GPU machine from the project root, right after `bash .whl/s2/install.sh`.
set -uo pipefail
t0=$(date +%s)
BUDGET_S=${BUDGET_S:-590}; EVAL_RESERVE_S=${EVAL_RESERVE_S:-130}; TRAIN1_S=${TRAIN1_S:-120}
PHASE=1 EVAL=0 PRIM=${PRIM:-1} TRAIN_S=$TRAIN1_S bash benchmarks/gpu_sweep_sync.sh
left=$(( BUDGET_S - ($(date +%s) - t0) - EVAL_RESERVE_S ))
echo "phase 1 took $(( $(date +%s) - t0 )) s; phase 2 trains for $(( left > 30 ? left : 30 )) s"
PHASE=2 EVAL=1 TRAIN_S=$(( left > 30 ? left : 30 )) bash benchmarks/gpu_sweep_sync.sh
echo "both phases: $(( $(date +%s) - t0 )) s"
