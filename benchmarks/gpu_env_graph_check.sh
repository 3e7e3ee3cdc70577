#!/usr/bin/env bash
# Does env.cuda_graph=true train without crashing? Session 11 (H200, code 4992170): the env step's graph
# replay segfaulted in the first training iteration at 4,096 and 16,384 worlds; session 9 (H100, 836f064)
# ran the same benchmark. Runs ON the GPU machine from the project root after the staging calls
# (docs/gpu.md). This code first (it keeps Warp's record of each capture, whose loss lets Warp unload CUDA
# modules a graph still launches), then, only if that crashes too, 836f064's code from the device's .git
# (which has it): a crash there as well points at the card or driver, not at a change since.
# Results: $OUT/env_graph/{head,836f064}.txt (faulthandler's traceback on a crash) and the rows' json.
set -uo pipefail
source benchmarks/gpu_common.sh
E=${OUT:-/tmp/out}/env_graph
prepare_gpu_run "$E"
W=${WORLDS:-4096}; S=${CHECK_S:-90}
run() {  # run NAME DIR: train_throughput --cuda-graph in DIR's code
  (cd "$2" && PYTHONPATH=/tmp/site:$PWD timeout "$S" python3 -X faulthandler benchmarks/train_throughput.py \
     --scene "$OLDPWD/.bench/train_sync_scene.pkl" --processed "$OLDPWD/.bench/processed_sync" --worlds "$W" \
     --cuda-graph --cpu-worlds 0 --out "$E/$1") > "$E/$1.log" 2>&1
  local rc=$?
  grep -v "iterations limit\|To disable\|it/s\|Extension modules" "$E/$1.log" \
    | tr '\r' '\n' | grep -v '^$' | tail -40 > "$E/$1.txt"
  echo "$1: exit $rc"; grep '^{"worlds"' "$E/$1.log" | cut -c1-400
  return $rc
}
run head . && exit 0
mkdir -p /tmp/old836 && git archive 836f064 demobot benchmarks conf plugins | tar x -C /tmp/old836 \
  && run 836f064 /tmp/old836
