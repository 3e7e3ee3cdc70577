#!/usr/bin/env bash
# The sync ablation sweep (issue 5) on one GPU: every ablation x SEEDS trained at once as separate
# processes (one GPU time-shared; a single process of a few thousand worlds leaves most of an H100 idle
# between kernel launches), then each evaluated; prior_only is evaluated per seed (it does not train).
# Runs ON the GPU machine from the project root, after shared/device/README.md's two staging runs
# (.whl/s2/install.sh). Carried in: .bench/train_sync_scene.pkl, .bench/processed_sync/, .whl/s3 (tqdm).
# Each phase fits one 10-minute command; PHASE=2 resumes every job of PHASE=1 on the same warm machine.
# EVAL=0 skips the evaluation after training (a phase 1 that leaves room for the compile and PRIM=1).
# Results: $OUT/sweep_phase$PHASE.tgz (metrics.csv, train_summary.json, eval.json per job, no checkpoints),
# readable by `python -m demobot.report <unpacked folder>` (layout <sweep>/sync/<ablation>/seed<N>/).
set -uo pipefail
source benchmarks/gpu_common.sh
# the jobs share 16 cores: one CPU thread each (their tensors live on the GPU)
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
PHASE=${PHASE:-1}; N=${N:-1024}; TRAIN_S=${TRAIN_S:-300}; EPISODES=${EPISODES:-256}
SEEDS=${SEEDS:-"0 1 2"}
ABLATIONS=${ABLATIONS:-"none no_prior no_clip no_pregrasp no_segment no_reset"}  # rl_only = no_prior (conf/ablation)
S=/tmp/sweep
mkdir -p "$S" "${OUT:-/tmp/out}"
pack() { tar czf "${OUT:-/tmp/out}/sweep_phase$PHASE.tgz" -C "$S" --exclude='*.pt' --exclude='policy' . ; }
common=(+task=sync sim=$SIM device=$DEVICE scene_file=.bench/train_sync_scene.pkl train.processed=.bench/processed_sync
        hydra.output_subdir=null eval.video=false eval.episodes="$EPISODES" ${EXTRA:-})  # EXTRA: more overrides, e.g. ppo.cuda_graph=true
prior_only() {  # the prior's replay for one seed (it does not train)
  python3 -m demobot "${common[@]}" stage=eval ablation=prior_only seed=$1 hydra.run.dir="$S/sync/prior_only/seed$1" \
    > "$S/prior_only_seed$1.log" 2>&1
  local row; row=$(grep -h ' / ' "$S/sync/prior_only/seed$1/eval.md" 2>/dev/null | tail -1)
  echo "prior_only seed $1: ${row:-no eval.md; log: $(tail -2 "$S/prior_only_seed$1.log")}"
}
if [ "$PHASE" = 1 ]; then
  prepare_gpu_run "$S"
  # one process first: it compiles the Warp kernels into ~/.cache/warp, which every later job then loads
  first=${SEEDS%% *}; prior_only "$first"
  pack
  # issue 2's physics-only rows, alone on the GPU before the sweep starts (PRIM=1)
  if [ "${PRIM:-0}" = 1 ]; then
    [ "${PRIM_S:-120}" -gt 0 ] && physics_rows "${PRIM_S:-120}" "${PRIM_WORLDS:-16384,65536,32768}"  # PRIM_S=0: small rows only
    # the buffers at about twice the measured peaks (sync 15 contacts / 60 rows, docs/results/contact_peaks/)
    [ -n "${PRIM_SMALL_WORLDS:-}" ] && physics_rows "${PRIM_SMALL_S:-70}" "$PRIM_SMALL_WORLDS" prim_small --nconmax 32 --njmax 128
  fi
  # the compiled kernels for the next fresh machine (files of at most 15 MB come back through $OUT)
  if [ "${WARPCACHE:-0}" = 1 ]; then
    pack_warp_cache ~/.cache/warp "${OUT:-/tmp/out}/warpcache.txz.part" &
  fi
  for s in ${SEEDS#"$first"}; do prior_only "$s" & done  # beside the training below
fi
t0=$(date +%s)
for a in $ABLATIONS; do
  for s in $SEEDS; do
    d="$S/sync/$a/seed$s"
    resume=null; [ "$PHASE" != 1 ] && [ -d "$d/checkpoints" ] && resume="$d"
    python3 -m demobot "${common[@]}" stage=train ablation=$a seed=$s train.num_envs="$N" train.iterations=1000000 \
      train.time_limit_s="$TRAIN_S" train.checkpoint_every=10 train.keep_checkpoints=1 train.export=false \
      train.resume="$resume" hydra.run.dir="$d" > "$S/train_${a}_seed${s}_phase$PHASE.log" 2>&1 &
  done
done
wait
echo "trained $(echo $ABLATIONS | wc -w) ablations x $(echo $SEEDS | wc -w) seeds in $(( $(date +%s) - t0 )) s"
pack
[ "${EVAL:-1}" = 1 ] || { echo "EVAL=0: no eval this phase"; ls "$S"/sync/*/*; exit 0; }
for a in $ABLATIONS; do
  for s in $SEEDS; do
    d="$S/sync/$a/seed$s"
    ck=$(ls "$d"/checkpoints/*.pt 2>/dev/null | tail -1)
    [ -n "$ck" ] || { echo "no checkpoint in $d"; continue; }
    python3 -m demobot "${common[@]}" stage=eval ablation=$a seed=$s eval.checkpoint="$ck" hydra.run.dir="$d" \
      > "$S/eval_${a}_seed${s}_phase$PHASE.log" 2>&1 &
  done
done
wait
pack
# the full method's policy (seed 0) for a rollout video rendered on the CPU machine (stage=eval sim=mujoco)
ck=$(ls "$S"/sync/none/seed0/checkpoints/*.pt 2>/dev/null | tail -1)
[ -n "$ck" ] && python3 scripts/policy_checkpoint.py "$ck" "${OUT:-/tmp/out}/policy_none_seed0_$(basename "$ck")"
grep -H "subgoals_reached_mean" "$S"/sync/*/seed*/eval.json 2>/dev/null
ls "$S"/sync/*/*
