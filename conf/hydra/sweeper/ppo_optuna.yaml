# @package hydra.sweeper
# Optuna over the PPO parameters (the report tuned table 4 with Optuna). Objective: mean sub-goals
# reached over the last 10 iterations that ended episodes, at the step budget train.iterations x
# train.num_envs x ppo.num_steps_per_env (demobot/app.py: objective). Maximised.
#   python -m demobot -m +task=sync stage=train hydra/sweeper=ppo_optuna train.iterations=200 \
#       "hydra.sweep.subdir=trial${hydra.job.num}"   # one folder per trial
# Needs `pip install hydra-optuna-sweeper==1.2.0 "sqlalchemy<2"` (optuna 2.10).
defaults:
  - optuna
direction: maximize
study_name: demobot_ppo
storage: null          # e.g. sqlite:///outputs/optuna.db to share a study between machines
n_trials: 20
n_jobs: 1
sampler:
  seed: 0
params:
  ppo.learning_rate: tag(log, interval(1.0e-4, 2.0e-3))
  ppo.desired_kl: tag(log, interval(0.002, 0.03))
  ppo.entropy_coef: tag(log, interval(1.0e-6, 1.0e-3))
  ppo.clip_param: interval(0.1, 0.3)
  ppo.gamma: choice(0.98, 0.99, 0.995)
  ppo.lam: choice(0.9, 0.95, 0.98)
  ppo.num_learning_epochs: choice(2, 4, 8)
  ppo.init_noise_std: interval(0.05, 0.3)
