#!/usr/bin/env bash
# docs/results/sync_grasp_session11/grasp_grid_one.sh NAME FINGERS PALM POINT : demo+process with that base grasp, then the lift trace with +0.25 rad on every flexion joint (grid: xargs -P 2 -L 1 over grid.txt)
set -u
ROOT=$(cd "$(dirname "$0")" && git rev-parse --show-toplevel)
N=$1; F=$2; PA=$3; PT=$4
D=/tmp/sync_grasp_grid/$N; mkdir -p $D; cd $D
export MUJOCO_GL=egl OMP_NUM_THREADS=1
O="task.demo.grasps.base={fingers:$F,palm:$PA,point:$PT}"
(python -m demobot +task=sync stage=demo "$O" hydra.run.dir=$D/h && python -m demobot +task=sync stage=process "$O" hydra.run.dir=$D/h) > log 2>&1 || { echo "$N FAILED $(tail -1 log)"; exit 0; }
P=$(ls -d $D/outputs/processed/sync/*/ | head -1)
cd "$ROOT"
g=$(python -c "import json; d=json.load(open('$P/process_report.json')); print(d['grasp']['left/base']['tip_dist_mm'], d['grasp']['left/base']['pinch_frames'])")
for sq in 0.25; do
  SQUEEZE=$sq python docs/results/sync_grasp_session11/lift_trace.py $P "$O" > $D/trace_$sq.txt 2>&1
  r=$(python - "$D/trace_$sq.txt" <<'PY'
import re, sys, ast
dzb, mvb, seg, done = -999, 0, 0, ""
for line in open(sys.argv[1]):
    m = re.search(r"seg=(\d) moved_mm=(\{.*?\}) dz_mm=(\{.*?\})", line)
    if m:
        seg = max(seg, int(m.group(1))); mv = ast.literal_eval(m.group(2)); dz = ast.literal_eval(m.group(3))
        if abs(mv["base"]) < 5000: dzb = max(dzb, dz["base"]); mvb = max(mvb, mv["base"])
    if line.startswith("done"): done = line.strip()
print(f"max_seg={seg} base_dz_max={dzb} base_moved_max={mvb} | {done}")
PY
)
  echo "$N F=$F P=$PA PT=$PT grasp=$g SQ=$sq $r"
done
