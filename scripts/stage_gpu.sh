#!/usr/bin/env bash
# Everything a GPU session carries that git does not, rebuilt in a fresh checkout (about 20 minutes on the
# 2-core CPU machine, 694 s of it Warp's sm_90 kernels in session 27; each part is skipped when already there):
#   .whl/s1, .whl/s1b, .whl/s1c, .whl/s1d, .whl/s2   the staged wheels (../shared/device/stage.sh, re-split by restage_gpu_wheels.sh)
#   .whl/s3                      tqdm (the GPU machine has none)
#   .bench/sync_scene.pkl, .bench/train_sync_scene.pkl   the sync scene, no URDF assets needed there
#   .bench/processed_sync/       the default synthetic sync demo, processed (stage=demo, stage=process) with the
#                                alignment before session 31 (what the GPU policies trained on)
#   .bench/processed_sync_smooth/  the same demo processed with today's defaults (docs/results/sync_drift_session31/)
#   TASKS="sync async": the same scene and processed demo for each (benchmarks/gpu_train_sync.sh TASK=async)
#   .bench/train_<task>_rigid_scene.pkl  each task's scene with rigid objects (physics.object_solref/solimp)
#   .bench/warpcache.txz.part*   Warp's kernels for sm_90, compiled here (scripts/warp_cuda_cache.py)
# Both folders are git-ignored through .git/info/exclude, so a device call copies them only when `carry`
# names them (docs/gpu.md: which call carries what).
set -euo pipefail
cd "$(dirname "$0")/.."
export MUJOCO_GL=${MUJOCO_GL:-egl}
for d in /.whl/ /.bench/; do grep -qx "$d" .git/info/exclude 2>/dev/null || echo "$d" >> .git/info/exclude; done
[ -d .whl/s1 ] || bash ../shared/device/stage.sh
bash scripts/restage_gpu_wheels.sh  # idempotent: re-splits an older checkout's two warp.so parts into three
if ! ls .whl/s3/tqdm-*.whl >/dev/null 2>&1; then
  mkdir -p .whl/s3 && python3 -m pip download -q --no-deps --only-binary=:all: --python-version 3.12 \
    --platform any tqdm -d .whl/s3
fi
mkdir -p .bench
# .bench/processed_<task>: the processed demo every GPU policy up to session 31 trained on (and its evals read),
# the alignment before its orientation smoothing (demobot/hands/alignment.py, smooth_orientation);
# .bench/processed_<task>_smooth: the same demo with the alignment's defaults since session 31
LEGACY_ALIGN="alignment.smooth_orientation=false"
# sync always: the physics rows' scene and the kernel cache below are built from its scene and demo (TASKS="async"
# alone once stopped at the copy of .bench/sync_scene.pkl, before the cache)
for task in $(echo sync ${TASKS:-} | tr ' ' '\n' | awk 'NF && !seen[$0]++'); do
  if [ ! -f ".bench/train_${task}_scene.pkl" ]; then
    python3 benchmarks/sim_throughput.py --task "$task" --export-scene ".bench/train_${task}_scene.pkl"
  fi
  if [ ! -f ".bench/train_${task}_rigid_scene.pkl" ]; then  # rigid objects and table (conf/task/README.md, physics)
    python3 benchmarks/sim_throughput.py --task "$task" --set "physics.object_solref=[0.01,1]" \
      "physics.object_solimp=[0.95,0.99,0.001]" --export-scene ".bench/train_${task}_rigid_scene.pkl"
  fi
  if [ ! -f ".bench/processed_${task}/processed.npz" ] || [ ! -f ".bench/processed_${task}_smooth/processed.npz" ]; then
    tmp=$(mktemp -d)
    (cd "$tmp" && python3 -m demobot +task="$task" stage=demo hydra.run.dir="$tmp/run" \
       && python3 -m demobot +task="$task" stage=process $LEGACY_ALIGN process.out_dir="$tmp/legacy" \
            hydra.run.dir="$tmp/run" \
       && python3 -m demobot +task="$task" stage=process process.out_dir="$tmp/smooth" hydra.run.dir="$tmp/run")
    for kind in legacy smooth; do
      # (an if, not `$([ $kind = smooth ] && echo _smooth)`: that substitution's status 1 for legacy made the
      # assignment fail and set -e stop the script before anything was copied)
      if [ "$kind" = smooth ]; then dst=".bench/processed_${task}_smooth"; else dst=".bench/processed_${task}"; fi
      art=$(ls -d "$tmp/$kind"/*/ | head -1)
      mkdir -p "$dst" && cp "$art"/processed.* "$art"/process_report.json "$dst/"
    done
    rm -rf "$tmp"
  fi
done
# the physics rows' scene (benchmarks/gpu_common.sh: physics_rows) is the sync one
[ -f .bench/sync_scene.pkl ] || cp .bench/train_sync_scene.pkl .bench/sync_scene.pkl
if ! ls .bench/warpcache.txz.part* >/dev/null 2>&1; then
  python3 scripts/warp_cuda_cache.py --scene .bench/train_sync_scene.pkl --processed .bench/processed_sync \
    --out /tmp/warpcache_sm90
  # named as benchmarks/gpu_common.sh looks for them (session 25 copied them as warpcache_sm90.*: the first
  # GPU call found no cache, compiled for minutes and was cut at 600 s before it packed its result)
  for f in /tmp/warpcache_sm90.txz.part*; do cp "$f" ".bench/warpcache.txz.${f##*.txz.}"; done
fi
du -sh .whl/* .bench
