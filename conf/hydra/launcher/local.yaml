# hydra/launcher=local: the jobs of a sweep as local processes (Hydra's joblib launcher, loky backend).
# Joblib's own default, n_jobs=-1, starts one job per CPU core at once; every job is a whole training
# run (its simulator worlds, its torch threads, on a GPU its share of GPU memory), so that default
# oversubscribes the machine. Two at a time is safe on a laptop or on one GPU; raise it with
# hydra.launcher.n_jobs=N where memory allows. Loky caps each job's OpenMP/MKL threads at
# cpu_count // n_jobs, so the jobs share the cores instead of fighting over them.
defaults:
  - joblib

n_jobs: 2
