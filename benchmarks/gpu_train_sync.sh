#!/usr/bin/env bash
# Residual PPO on the sync task with mujoco_warp on the GPU machine, as run for docs/results/train_sync_gpu/.
# Runs ON the GPU machine from the project root, after shared/device/README.md's two staging runs.
# Carried in: .bench/train_sync_scene.pkl (Scene.save of the sync scene), .bench/processed_sync/ (the processed
# 15-s synthetic demo), .whl/s3 (tqdm). Each phase fits one 10-minute command; phase 2 resumes phase 1.
#   PHASE=1: install tqdm, eval of the prior replay (ablation=prior_only, beside the training), train for
#            TRAIN_S seconds, eval
#   PHASE=2, 3, ...: train for TRAIN_S more seconds (resuming the phase before), eval; each phase packs its
#            results into $OUT. EXTRA: more overrides for training and eval (e.g. ppo.cuda_graph=true).
#   WARM=<file>: on a machine without the phase before (it was taken back, or the session ended), go on from
#            that phase's policy_phase*.pt (carried in, e.g. under .bench/) with fresh worlds (train.warm_start).
# SCENE=<file>: another scene file (e.g. .bench/train_<task>_rigid_scene.pkl, benchmarks/sim_throughput.py --set).
# TASK=async (default sync) trains another task from .bench/train_<task>_scene.pkl and .bench/processed_<task>
# (scripts/stage_gpu.sh builds both for TASKS="sync async"). PROCESSED=<dir> another processed demo (e.g.
# .bench/processed_sync_smooth: the alignment since session 31; .bench/processed_<task> is the one before).
set -uo pipefail
source benchmarks/gpu_common.sh
PHASE=${PHASE:-1}; N=${N:-4096}; TRAIN_S=${TRAIN_S:-300}; EPISODES=${EPISODES:-512}
# results are packed after every step, and every PACK_EVERY_S (60) s while it trains: a command cut off by its
# time limit still returns what it finished (session 25 lost a whole call's training that way); written
# under another name and moved, so a cut never leaves a half-written archive in $OUT
archive="${OUT:-/tmp/out}/runs_phase$PHASE.tgz"
pack() { tar czf "$archive.part" -C "$R" --exclude='*.pt' . && mv "$archive.part" "$archive"; }
TASK=${TASK:-sync}
# where the phases run, on the machine: one folder per task, so a second task on a warm machine does not go on
# in the first's train<PHASE> (session 34's async call did, and its policy was pruned for sync's checkpoint)
R=${RUNS_DIR:-/tmp/runs/$TASK}
mkdir -p "$R" "${OUT:-/tmp/out}"
common=(+task=$TASK sim=$SIM device=$DEVICE scene_file=${SCENE:-.bench/train_${TASK}_scene.pkl} train.processed=${PROCESSED:-.bench/processed_$TASK}
        hydra.output_subdir=null ${EXTRA:-})
prev="$R/train$((PHASE - 1))"
from=()  # what the training goes on from: nothing (phase 1), the phase before on this machine, or WARM
if [ "$PHASE" = 1 ]; then
  prepare_gpu_run "$R"
  # the prior's replay runs beside the training (another process on the same GPU), not before it
  # (final thresholds, then the curricula's start, which is where "trained" leaves the prior)
  ( for th in final trained; do
      python3 -m demobot "${common[@]}" stage=eval ablation=prior_only eval.episodes="$EPISODES" eval.video=false \
        eval.thresholds=$th hydra.run.dir="$R/prior_only_$th"
    done > "$R/prior_only.log" 2>&1 ) &
elif [ -d "$prev" ]; then
  from=("train.resume=$prev")
elif [ -n "${WARM:-}" ]; then
  from=("train.warm_start=$(realpath "$WARM")")
  prepare_gpu_run "$R"  # a fresh machine
else
  echo "PHASE=$PHASE: no $prev on this machine; set WARM to the phase before's policy file" >&2; exit 2
fi
( while sleep "${PACK_EVERY_S:-60}"; do pack; done ) &
packer=$!
python3 -m demobot "${common[@]}" stage=train train.num_envs="$N" train.iterations=100000 train.time_limit_s="$TRAIN_S" \
  train.checkpoint_every=10 train.keep_checkpoints=1 train.export=false "${from[@]}" \
  hydra.run.dir="$R/train$PHASE" 2>&1 | tail -5
kill "$packer" 2>/dev/null; wait "$packer" 2>/dev/null
pack
ck=$(ls "$R"/train$PHASE/checkpoints/*.pt 2>/dev/null | tail -1)
# a training that failed (a config error, say) left no checkpoint: say so once, instead of an eval's traceback each
[ -n "$ck" ] || { echo "no checkpoint under $R/train$PHASE: the training failed (its error is above)" >&2; exit 1; }
# the full checkpoint (reset buffers of every world) is over the 16 MB a call brings back; its policy is not,
# and it is what a later phase on another machine (WARM=) or in another session goes on from
python3 scripts/policy_checkpoint.py "$ck" "${OUT:-/tmp/out}/policy_phase${PHASE}_$(basename "$ck")"
# at the task's final thresholds (eval.thresholds=final, the default) and at those training had got to
for th in final trained; do
  python3 -m demobot "${common[@]}" stage=eval eval.episodes="$EPISODES" eval.video=false eval.checkpoint="$ck" \
    eval.thresholds=$th hydra.run.dir="$R/eval${PHASE}_$th" 2>&1 | tail -3
done
wait  # the prior's replay
tail -3 "$R/prior_only.log" 2>/dev/null
pack
ls -la "$R"/*
