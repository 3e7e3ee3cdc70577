# metrics.csv plus Weights & Biases. mode auto = online when you are logged in (WANDB_API_KEY or
# ~/.netrc), else offline (sync later with `wandb sync <run>/wandb/offline-run-*`). A wandb failure
# (no network, no account) warns once and the run goes on with the CSV.
name: wandb
project: demobot
entity: null
mode: auto
