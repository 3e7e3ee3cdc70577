# Sourced by benchmarks/gpu_*.sh on the GPU machine (from the project root, after the staging runs of
# ../shared/device/README.md): the environment every GPU script needs, and the Warp kernel cache.
export PYTHONPATH=/tmp/site:$PWD PYTHONUNBUFFERED=1
SIM=${SIM:-mujoco_warp}; DEVICE=${DEVICE:-cuda}

# The kernel cache built without a GPU by scripts/warp_cuda_cache.py (or brought back from an earlier
# machine by WARPCACHE=1 of gpu_sweep_sync.sh), carried in as .bench/warpcache.txz.part*: a fresh machine
# then skips the ~3-minute compile for every module whose hash matches.
restore_warp_cache() {
  if ls .bench/warpcache.txz.part* >/dev/null 2>&1; then
    mkdir -p ~/.cache/warp && cat .bench/warpcache.txz.part* | tar xJf - -C ~/.cache/warp \
      && echo "warp cache restored: $(ls ~/.cache/warp/*/ | wc -l) entries"
  fi
}

# pack_warp_cache DIR PREFIX: DIR as PREFIXaa, PREFIXab, ... (xz tar in 15-MB pieces: a device call returns
# files of at most 16 MB); restore_warp_cache reads them back. Also used by scripts/warp_cuda_cache.py.
# Only what a GPU loads goes in (PTX, CUBIN, meta): the CPU builds (.cpp, .o), the generated CUDA sources
# (.cu) and MathDx's link-time objects (.lto) are for compiling, and dropping them takes sm_90's 89 modules
# from 12.9 to 3.0 MB, which fits beside .whl/s2 in the second staging call's 64 MiB (session 6: with them
# it did not, and the machine compiled for over 140 s).
pack_warp_cache() {
  tar cJf - --exclude='*.cpp' --exclude='*.o' --exclude='*.cu' --exclude='*.lto' -C "$1" . | split -b 15M - "$2"
}

# source_hash: one sha1 over the package, configs and benchmarks (the same on the device and here)
source_hash() {
  find demobot conf benchmarks -type f \( -name '*.py' -o -name '*.yaml' -o -name '*.sh' \) | LC_ALL=C sort \
    | xargs sha1sum | sha1sum | cut -c1-12
}

# prepare_gpu_run DIR: the card and commit into DIR; tqdm into /tmp/site and the Warp cache restored once
# per machine (a script that calls another, e.g. gpu_physics_and_train_one_call.sh -> gpu_train_sync.sh,
# does not install and untar twice).
prepare_gpu_run() {
  mkdir -p "$1"
  # (a CPU check of a script, SIM=mujoco DEVICE=cpu, has no nvidia-smi)
  nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv > "$1/card.txt" 2>/dev/null \
    || echo "no GPU: nvidia-smi not found" > "$1/card.txt"
  git log -1 --format='%H %cd' > "$1/commit.txt" 2>/dev/null || true
  # the device's copy of .git can be older than the files it runs (session 9): the sources' hash, which
  # `source_hash` gives here too, is what names the code
  echo "source_hash $(source_hash)" >> "$1/commit.txt"
  # the once-per-machine mark (GPU_PREPARED_MARK: a test's own, so a run here does not mark this machine prepared)
  local mark=${GPU_PREPARED_MARK:-/tmp/.demobot_gpu_prepared}
  [ -e "$mark" ] && return 0
  python3 -m pip install -q --no-index --no-deps --target /tmp/site .whl/s3/*.whl
  restore_warp_cache
  touch "$mark"
}

# physics_rows SECONDS WORLDS: issue 2's physics-only rows on the primitive-collider sync scene, mujoco_warp
# at each world count against one CPU MuJoCo thread of this machine, into $OUT/prim (json + md)
# (a third argument names the result folder, the rest go to sim_throughput.py: `physics_rows 60 65536 prim_small
# --nconmax 32 --njmax 128`)
physics_rows() {
  local seconds=$1 worlds=$2 dir=${3:-prim}
  shift $(( $# < 3 ? $# : 3 ))
  timeout "$seconds" python3 benchmarks/sim_throughput.py --scene .bench/sync_scene.pkl --backends mujoco_warp \
    --worlds "$worlds" --seconds 2 --out "${OUT:-/tmp/out}/$dir" "$@" 2>&1 | tail -12
}
