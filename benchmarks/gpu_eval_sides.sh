#!/usr/bin/env bash
# Evaluations of one policy file under several settings, side by side in one call: every side is its own process
# on the same GPU (as the prior's replay runs beside a training in gpu_train_sync.sh), so four sides take about
# the time of one. For a call with little device time left: no training, only what the policy does.
# Runs ON the GPU machine from the project root, after the staging calls (docs/gpu.md).
#   POLICY=<file>   a policy file (policy_phase*.pt of gpu_train_sync.sh, e.g. under .bench/)
#   SIDES="name1: overrides; name2: overrides; ..."   each side's extra overrides (may be empty)
#   TASK, SCENE, PROCESSED, EPISODES, EXTRA as in gpu_train_sync.sh (EXTRA goes to every side)
# Each side's eval.md is copied to $OUT/<name>.md as soon as it finishes (a call cut off keeps those done; a call
# brings back 8 files at most), and everything (eval.json, logs, card) is packed into $OUT/evals.tgz at the end.
set -uo pipefail
source benchmarks/gpu_common.sh
: "${POLICY:?POLICY=<policy file>}" "${SIDES:?SIDES=\"name: overrides; ...\"}"
TASK=${TASK:-sync}; EPISODES=${EPISODES:-256}; OUT=${OUT:-/tmp/out}
R=${RUNS_DIR:-/tmp/evals}
prepare_gpu_run "$R"
IFS=';' read -ra sides <<< "$SIDES"
for side in "${sides[@]}"; do
  name=$(echo "${side%%:*}" | xargs); over=${side#*:}
  [ -n "$name" ] || continue
  # shellcheck disable=SC2086  # the overrides are words
  ( python3 -m demobot +task=$TASK sim=$SIM device=$DEVICE scene_file=${SCENE:-.bench/train_${TASK}_scene.pkl} \
      train.processed=${PROCESSED:-.bench/processed_$TASK} hydra.output_subdir=null ${EXTRA:-} $over stage=eval \
      eval.episodes="$EPISODES" eval.video=false eval.checkpoint="$(realpath "$POLICY")" \
      hydra.run.dir="$R/$name" > "$R/$name.log" 2>&1
    rc=$?; cp "$R/$name/eval.md" "$OUT/$name.md" 2>/dev/null || tail -3 "$R/$name.log"
    echo "$name: rc $rc $(grep -m1 '^| [0-9]' "$R/$name/eval.md" 2>/dev/null)" ) &
done
wait
tar czf "$OUT/evals.tgz.part" -C "$R" . && mv "$OUT/evals.tgz.part" "$OUT/evals.tgz"
