# DemoBot primary config. Every plug-in kind is a config group of the same name (conf/<kind>/);
# the task is chosen on the command line: `python -m demobot +task=sync [ablation=no_reset]`.
defaults:
  - sim: auto
  - actuator: ideal_pd
  - reset: success_gated
  - reward_term: [reach, grasp, goal, reach_bonus, lift_bonus, goal_bonus, sync_bonus, switch_bonus]
  - curriculum: [goal_threshold, pre_grasp]   # +curriculum=reach_threshold adds the reach annealing (conf/curriculum/README.md)
  - hand_estimator: synthetic
  - object_estimator: icp
  - pose_refiner: peg_hole
  - retargeter: fingertip_ik
  - arm_ik: dls_collision   # a collision-free, continuous prior the arms can follow (conf/arm_ik/README.md)
  - segmenter: keyframe
  - logger: csv
  - _self_
  - ablation: none   # after _self_: an ablation file's overrides win over the values below

stage: all            # the main job: demo -> process -> train -> eval (demobot/stages/__init__.py: STAGES)
seed: 0
device: auto          # auto = cuda if available, else cpu

# What `ablation=` files switch (conf/ablation/); the full method has all of them on.
method:
  motion_prior: true     # no_prior: RL from scratch around the home pose
  residual_clip: 0.25    # rad; no_clip: null
  temporal_segments: true  # no_segment: one monolithic trajectory indexed by global time

env:                  # the residual-RL environment (demobot/envs/config.py)
  decimation: 4       # physics substeps per control step: 0.005 s physics -> 50 Hz control
  segment_timeout: 2.0  # a segment fails after this many times its demo duration ...
  timeout_pad_s: 1.0  # ... plus this many seconds
  timeout_terminal: true  # that timeout is a failure: terminated, not bootstrapped (false: truncated)
  delta_reach: 0.01   # m: the palm this close to its reach target (the demo's palm at the reach keyframe, carried with the object)
  delta_reach_rot: 0.26  # rad (15 deg): ... and turned this close to the demo palm's orientation there; null = position only (a wrist in place with the hand turned away met it: learning_log session 23)
  reach_min_phase: 0.0  # a reach counts only once its segment's clock is past this fraction of the demo's reach (0: any time, the report's)
  goal_min_phase: 0.0   # ... and a goal sub-goal once past this fraction of its segment's demo (0: any time; early, the prior's restart jumps the arm)
  delta_lift: 0.05    # m of the object's lowest keypoint above the table
  lift_hold_s: 0.0    # s it must stay that high before grasp_and_lift is met (0: at once, the report's; a toss met it)
  goal_hold_s: 0.0    # s d_goal must stay under delta_goal before a goal sub-goal is met (0: at once, the report's; a peg passing at 0.7 m/s met it)
  delta_goal: 0.02    # m mean keypoint distance (the goal_threshold curriculum overrides it)
  drop_height: 0.01   # m: an object this low during an in-air goal segment was dropped
  fall_height: 0.10   # m below the table top: the object left the table
  topple_drop: 0.03   # m: an object's highest keypoint this far below its start before a goal segment = knocked over (failure); null = off
  max_qvel: 500.0     # rad/s or m/s: a world with any |qvel| past this blew up: a fault, reset like NaN (faults/blowup; faults/max_qvel logs the largest); null = off
  grasp_region: null  # m: r_grasp to the surface within this of the demo's fingertips at the grasp; null = all (table 2)
  assembly_goal: world  # the peg's sub-goal from task.assembly.from on: world (the demo's keypoints) | hole (relative to the hole, carried to it)
  switch_blend_s: null  # s: after a sub-goal a_demo fades from where it stood into the new segment's demo; null = restarts at once (the report's)
  switch_blend_into: null  # segment labels whose switch in blends (e.g. [insert]); null = every switch
  hold_squeeze: null  # rad on each hand's flexion targets in the goal segments where it carries its object (the grip); null = the prior's (the report's)
  finished_robot_residual: true  # false: a robot done with its part (async's left arm after the release) follows the prior alone
  waiting_robot_residual: true   # false: a robot whose part has not begun (async's right arm in the base's part) follows the prior alone
  arm_on_prior: null             # segment labels (e.g. [insert]) where every arm follows the prior alone, the hands keep their residual
  reach_twist_free: null         # axis-symmetric objects (e.g. [peg]) whose reach checks the palm's rotation without its twist about their axis
  sync_window_s: 0.5  # B_sync window w
  velocity_feedforward: true  # the actuator's qd_des = the demo's velocity (false: 0, the arms lag the prior)
  cuda_graph: false   # each env step and masked reset replayed as one CUDA graph (CUDA + mujoco_warp; demobot/envs/step_graph.py)

train:                # stage `train`: residual PPO (demobot/rl/trainer.py)
  enabled: true       # ablation=prior_only turns it off
  num_envs: 8         # worlds; a GPU run uses thousands (train.num_envs=4096 sim=mujoco_warp)
  iterations: 10
  checkpoint_every: 5
  keep_checkpoints: 3
  time_limit_s: null  # stop cleanly after this many seconds (checkpoint written; continue with resume)
  resume: null        # a checkpoint file, a run folder, or auto (the newest of this task/ablation/seed)
  warm_start: null    # a policy-only checkpoint (scripts/policy_checkpoint.py): go on from its policy, optimizer,
                      # curricula and counters with fresh worlds (a run moved to another machine)
  warm_start_fresh_curricula: []  # curricula (by config name, e.g. [goal_threshold]) a warm start leaves at their
                      # configured start instead of the checkpoint's state: re-open a threshold the policy stalled at
  warm_start_hold: 45 # iterations after a warm start in which no curriculum judges: fresh worlds start in lockstep
                      # and take ~45-90 iterations to mix (sync, 16,384 worlds: docs/results/gpu_session32/)
  resume_search:      # where resume=auto looks (relative to the working directory)
    - outputs/${oc.select:task.task_name,no_task}/${hydra:runtime.choices.ablation}/seed${seed}/*
    - outputs/multirun/*/${oc.select:task.task_name,no_task}/${hydra:runtime.choices.ablation}/seed${seed}
  processed: null     # a processed-demo folder; null = stages demo and process (cached) make it
  export: true        # TorchScript + ONNX policy with its observation normalizer in <run>/policy/

eval:                 # stage `eval`: episodes from randomized initial object poses (always from s0)
  episodes: 20
  num_envs: null      # null = one world per episode
  thresholds: final   # final: every curriculum at its end (delta_goal 2 mm, delta_reach 1 cm, delta_reach_rot 0.26 rad); trained: the checkpoint's
  checkpoint: null    # a .pt file, a run folder, or auto (newest of this task/ablation/seed); null = this run's own (auto for stage=eval alone)
  video: true         # rollout.mp4 of the first episode (needs offscreen GL: MUJOCO_GL=egl)
  video_world: 0      # whose first episode the video shows (one world per episode: episode k is world k)
  video_camera: front

ppo:                  # report table 4 (demobot/rl/ppo.py: PPOConfig)
  num_steps_per_env: 24
  num_learning_epochs: 4
  num_mini_batches: 32
  min_mini_batch_size: 256  # fewer minibatches when a batch is small (a few CPU worlds); never binds at 4096 worlds
  learning_rate: 5.0e-4
  schedule: adaptive
  desired_kl: 0.008
  min_learning_rate: 1.0e-5  # the adaptive schedule's bounds (rsl_rl's); at a few CPU worlds the KL can stay above 2x desired at the floor
  max_learning_rate: 1.0e-2
  gamma: 0.99
  lam: 0.95
  clip_param: 0.2
  value_loss_coef: 0.5
  use_clipped_value_loss: true
  entropy_coef: 5.0e-5
  bound_loss_coef: 0.0  # penalty on policy means beyond the residual clip (rl_games' bounds loss; 0 = off, table 4)
  action_bound: null    # rad; null = method.residual_clip
  max_grad_norm: 1.0
  empirical_normalization: true
  obs_clip: null       # clamp the normalised observation to +-obs_clip (null: off, table 4's; docs/rl.md)
  value_normalization: true
  init_noise_std: 0.1
  cuda_graph: false    # GPU: replay the update's minibatch step from a captured CUDA graph (less host overhead)
  fused_adam: false    # Adam's fused kernel (one launch for all parameters)
  matmul_precision: null  # "high": TF32 matrix products (process-wide torch.set_float32_matmul_precision); null: torch's default

scene_file: null      # a scene written by Scene.save (machines without the URDF assets); null = build it

scene_check:          # stage `scene`: build the task's scene, hold the home pose, log rewards and contacts
  num_worlds: 8
  steps: 50           # control steps
  decimation: 4       # physics substeps per control step

demo:                 # stage `demo`: the task's synthetic demonstration folder (demobot/demo/format.py)
  dir: outputs/demos/${oc.select:task.task_name,no_task}
  overwrite: false    # regenerate even when the folder matches the task's demo script
  script_overrides: null  # e.g. {durations: {reach: 1.0, ...}} for a shorter demo

process:              # stage `process`: demo folder -> processed-demo artifact (demobot/pipeline/)
  demo_dir: null      # a demo folder; null = demo.dir (the synthetic demo of stage `demo`)
  out_dir: outputs/processed/${oc.select:task.task_name,no_task}
  overwrite: false    # reprocess even when inputs and configs match a cached artifact

alignment:            # report eq. 1 (demobot/hands/alignment.py)
  iters: 300
  lr: 0.01
  w_prior: 1.0        # stay near the estimated articulation
  w_smooth: 10.0      # temporal smoothness of theta and t
  w_smooth_rot: 300.0 # ... and of the hand's orientation (docs/results/sync_drift_session31/)
  w_accel: 300.0      # ... and the second differences of theta, t and the orientation
  smooth_orientation: true  # false: smooth the correction to the estimated orientation instead (before session
                            # 31: it keeps the estimator's noise); the demo the GPU policies trained on
  robust_px: 20.0     # Geman-McClure scale of the 2D term
  w_depth: 1000.0     # RGB-D term; 0 = eq. 1 alone
  flesh: 0.01         # m, a joint lies this far behind the skin it is seen on

mano:
  model_dir: null     # folder with your MANO_RIGHT.pkl / MANO_LEFT.pkl; null = the open skeleton
  use_pca: false
  ncomps: 45

plugins:
  modules: []         # extra modules to import, e.g. [plugins.upright] for the example in plugins/
  paths: ["${hydra:runtime.cwd}"]  # put on sys.path first, so a project folder like plugins/ imports

hydra:
  job:
    chdir: false
  run:
    dir: outputs/${oc.select:task.task_name,no_task}/${hydra:runtime.choices.ablation}/seed${seed}/${now:%Y%m%d-%H%M%S}
  sweep:
    dir: outputs/multirun/${now:%Y%m%d-%H%M%S}
    subdir: ${oc.select:task.task_name,no_task}/${hydra:runtime.choices.ablation}/seed${seed}
  searchpath:
    - file://plugins/conf
