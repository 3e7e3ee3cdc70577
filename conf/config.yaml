# DemoBot primary config. Every plug-in kind is a config group of the same name (conf/<kind>/);
# the task is chosen on the command line: `python -m demobot +task=sync [ablation=no_reset]`.
defaults:
  - sim: auto
  - actuator: ideal_pd
  - reset: success_gated
  - reward_term: [reach, grasp, goal, reach_bonus, lift_bonus, goal_bonus]
  - curriculum: [goal_threshold, pre_grasp]
  - hand_estimator: synthetic
  - object_estimator: icp
  - pose_refiner: peg_hole
  - retargeter: fingertip_ik
  - arm_ik: dls
  - segmenter: keyframe
  - _self_
  - ablation: none   # after _self_: an ablation file's overrides win over the values below

stage: scene          # which stage runs (demobot/stages/__init__.py: STAGES)
seed: 0
device: auto          # auto = cuda if available, else cpu

# What `ablation=` files switch (conf/ablation/); the full method has all of them on.
method:
  motion_prior: true     # no_prior: RL from scratch around the home pose
  residual_clip: 0.25    # rad; no_clip: null
  temporal_segments: true  # no_segment: one monolithic trajectory indexed by global time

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
  w_smooth: 10.0      # temporal smoothness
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
