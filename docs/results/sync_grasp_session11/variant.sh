#!/usr/bin/env bash
# docs/results/sync_grasp_session11/variant.sh NAME OVERRIDES... (from the project root): demo + process with the overrides, then the prior diagnostics and lift traces
set -u
ROOT=$(cd "$(dirname "$0")" && git rev-parse --show-toplevel)
N=$1; shift
D=/tmp/sync_grasp_$N; mkdir -p $D; cd $D
export MUJOCO_GL=egl
(python -m demobot +task=sync stage=demo "$@" hydra.run.dir=$D/h && python -m demobot +task=sync stage=process "$@" hydra.run.dir=$D/h) > log 2>&1 || { tail -3 log; exit 1; }
P=$(ls -d $D/outputs/processed/sync/*/ | head -1)
cd "$ROOT"
python -c "import json; d=json.load(open('$P/process_report.json')); print('grasp', d['grasp']['left/base'])"
python -m demobot.diagnostics.prior_replay $P +task=sync "$@" 2>&1 | python -c "
import json,sys; d=json.load(sys.stdin); print('off', max(d['palm_off_target_mm']['left']), 'pen', max(d['table_penetration_mm']['left']))"
for sq in ${SQS:-0 0.15 0.25}; do
  echo "SQ=$sq: $(SQUEEZE=$sq python docs/results/sync_grasp_session11/lift_trace.py $P "$@" 2>&1 | grep 'seg=[1-9]' | tail -1 | sed 's/np.float64(\([0-9.]*\))/\1/g' | cut -c1-150)"
done
