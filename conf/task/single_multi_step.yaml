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
assembly: {peg: peg, hole: base, from: insert, inserted: insert}  # where pose_refiner=peg_hole applies
demo:
  fps: 30
  durations: {start: 0.5, reach: 2.0, grasp_and_lift: 2.5, goal: 2.0, hold: 0.5}
  lift_height: 0.10
  hand_start: {right: [-0.10, -0.15, 1.00]}
  grasps:
    base: {fingers: [1, 0, 0], palm: [0, 0, -1], point: [0.0, 0.0, 0.04]}
    peg: {fingers: [1, 0, 0], palm: [0, 0, -1], point: [0.0, 0.0, 0.07]}
  goals:
    place_base: {base: {pos: [0.05, 0.02, 0.7502]}}
    align: {peg: {relative_to: base, pos: [0.0, 0.0, 0.15]}}
    insert: {peg: {relative_to: base, pos: [0.0, 0.0, 0.012]}}
  camera: {width: 640, height: 480, fy: 600.0, pos: [1.05, 0.0, 1.60], look_at: [-0.10, 0.0, 0.95]}
