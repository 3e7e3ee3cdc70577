# Single-arm multi-step place-and-assembly (report sec. 4.1, real robot): pick and place the base,
# then grasp the peg and insert it.
name: assembly
task_name: single_multi_step
robots:
  - {name: arm, arm: ur3, hand: allegro_right, base_pos: [-0.40, 0.0, 0.0], base_yaw: 0.0}
objects:
  - {name: base, shape: base_with_hole, hand: arm, pos: [0.0, 0.15], yaw: 0.0,
     params: {size: [0.08, 0.08, 0.05], peg_radius: 0.012, clearance: 0.001, hole_depth: 0.04}}
  - {name: peg, shape: peg, hand: arm, pos: [0.0, -0.15], yaw: 0.0, params: {radius: 0.012, length: 0.10}}
segments:
  - {label: reach_base, stage: reach, objects: [base]}
  - {label: lift_base, stage: grasp_and_lift, objects: [base]}
  - {label: place_base, stage: goal, objects: [base]}
  - {label: release_base, stage: goal, objects: [base]}
  - {label: reach_peg, stage: reach, objects: [peg]}
  - {label: lift_peg, stage: grasp_and_lift, objects: [peg]}
  - {label: align, stage: goal, objects: [peg]}
  - {label: insert, stage: goal, objects: [peg]}
bonuses: []
