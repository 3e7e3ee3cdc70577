# Asynchronous bimanual assembly (report sec. 4.1): the left arm places the base, then the right arm
# inserts the handle into it. 11 sub-goals; entering the right arm's phase is the "switch phase".
name: assembly
task_name: async
robots:
  - {name: left, arm: panda, hand: allegro_left, base_pos: [-0.55, 0.30, 0.0], base_yaw: 0.0}
  - {name: right, arm: panda, hand: allegro_right, base_pos: [-0.55, -0.30, 0.0], base_yaw: 0.0}
objects:
  - {name: base, shape: base_with_hole, hand: left, pos: [0.05, 0.20], yaw: 0.0,
     params: {size: [0.08, 0.08, 0.05], peg_radius: 0.012, clearance: 0.001, hole_depth: 0.04}}
  - {name: handle, shape: handle, hand: right, pos: [0.05, -0.20], yaw: 0.0,
     params: {radius: 0.012, length: 0.08, grip_size: [0.10, 0.03, 0.03]}}
segments:
  - {label: reach_base, stage: reach, objects: [base]}
  - {label: lift_base, stage: grasp_and_lift, objects: [base]}
  - {label: carry_base, stage: goal, objects: [base]}
  - {label: place_base, stage: goal, objects: [base]}
  - {label: release_base, stage: goal, objects: [base]}
  - {label: reach_handle, stage: reach, objects: [handle]}
  - {label: lift_handle, stage: grasp_and_lift, objects: [handle]}
  - {label: carry_handle, stage: goal, objects: [handle]}
  - {label: align, stage: goal, objects: [handle]}
  - {label: pre_insert, stage: goal, objects: [handle]}
  - {label: insert, stage: goal, objects: [handle]}
bonuses: [switch]
switch_segment: 5
