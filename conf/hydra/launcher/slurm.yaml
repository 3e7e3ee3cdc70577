# hydra/launcher=slurm: every job of a sweep as one Slurm job (Hydra's submitit launcher). An example:
# edit partition/account/gres for your cluster, or override on the command line, e.g.
#   python -m demobot -m +task=sync ablation=none,no_reset seed=0,1,2,3,4 stage=all \
#     sim=mujoco_warp train.num_envs=4096 hydra/launcher=slurm hydra.launcher.partition=gpu
# Submitit writes each job's sbatch script and logs to <sweep>/.submitit/<job id>/; a job that fails
# leaves <job>/FAILED and the others go on (demobot/app.py), `python -m demobot.report <sweep>` lists it.
# Not run against a real Slurm cluster here: composed and instantiated in tests/test_config.py only.
defaults:
  - submitit_slurm

partition: null        # null = the cluster's default partition
account: null
qos: null
timeout_min: 720       # wall time per job (minutes). A longer run: train.time_limit_s a few minutes below
                       # this stops cleanly with a checkpoint; rerun the sweep with train.resume=auto
max_num_timeout: 0     # submitit requeues on timeout only when > 0; a requeued job restarts from scratch
                       # unless it resumes, so leave it at 0 and resume explicitly as above
nodes: 1
tasks_per_node: 1      # one training process per job
gpus_per_node: 1       # one GPU per job (sim=mujoco_warp); 0 or null for CPU-only jobs
cpus_per_task: 8
mem_gb: 64
array_parallelism: 64  # most jobs of the sweep running at once
setup:                 # shell lines run in the sbatch script before the job starts
  - export MUJOCO_GL=egl   # offscreen rendering for eval's rollout.mp4 on headless nodes
