# Synchronous bimanual assembly (report sec. 4.1): both arms grasp the base and the peg and assemble
# them in mid-air. 5 sub-goals; the B_sync bonus rewards both hands reaching their goals together.
name: assembly
task_name: sync
robots:
  - {name: left, arm: panda, hand: allegro_left, base_pos: [-0.55, 0.30, 0.0], base_yaw: 0.0}
  - {name: right, arm: panda, hand: allegro_right, base_pos: [-0.55, -0.30, 0.0], base_yaw: 0.0}
objects:
  - {name: base, shape: base_with_hole, hand: left, pos: [0.0, 0.15], yaw: 0.0,
     params: {size: [0.08, 0.08, 0.05], peg_radius: 0.012, clearance: 0.001, hole_depth: 0.04}}
  - {name: peg, shape: peg, hand: right, pos: [0.0, -0.15], yaw: 0.0, params: {radius: 0.012, length: 0.10}}
segments:
  - {label: reach, stage: reach, objects: [base, peg]}
  - {label: lift, stage: grasp_and_lift, objects: [base, peg]}
  - {label: align, stage: goal, objects: [base, peg]}
  - {label: pre_insert, stage: goal, objects: [base, peg]}
  - {label: insert, stage: goal, objects: [base, peg]}
bonuses: [sync]
