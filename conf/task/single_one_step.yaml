# Single-arm one-step assembly (report sec. 4.1, real robot): the base is fixed on the table; grasp
# the peg and insert it. UR3 + Allegro right stand in for the report's UR-3e + XHand.
name: assembly
task_name: single_one_step
robots:
  - {name: arm, arm: ur3, hand: allegro_right, base_pos: [-0.40, 0.0, 0.0], base_yaw: 0.0}
objects:
  - {name: base, shape: base_with_hole, pos: [0.0, 0.12], yaw: 0.0, fixed: true,
     params: {size: [0.08, 0.08, 0.05], peg_radius: 0.012, clearance: 0.001, hole_depth: 0.04}}
  - {name: peg, shape: peg, hand: arm, pos: [0.0, -0.12], yaw: 0.0, params: {radius: 0.012, length: 0.10}}
segments:
  - {label: reach, stage: reach, objects: [peg]}
  - {label: lift, stage: grasp_and_lift, objects: [peg]}
  - {label: carry, stage: goal, objects: [peg]}
  - {label: align, stage: goal, objects: [peg]}
  - {label: insert, stage: goal, objects: [peg]}
bonuses: []
