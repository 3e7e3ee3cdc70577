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
assembly: {peg: peg, hole: base, from: insert, inserted: insert}  # where pose_refiner=peg_hole applies
demo:
  fps: 30
  durations: {start: 0.5, reach: 2.0, grasp_and_lift: 2.5, goal: 2.0, hold: 0.5}
  lift_height: 0.10
  hand_start: {right: [-0.10, -0.15, 1.00]}
  grasps:
    peg: {fingers: [1, 0, 0], palm: [0, 0, -1], point: [0.0, 0.0, 0.07]}
  goals:
    carry: {peg: {pos: [0.0, 0.0, 0.95]}}
    align: {peg: {relative_to: base, pos: [0.0, 0.0, 0.15]}}
    insert: {peg: {relative_to: base, pos: [0.0, 0.0, 0.012]}}
  camera: {width: 640, height: 480, fy: 600.0, pos: [1.05, 0.0, 1.60], look_at: [-0.10, 0.0, 0.95]}
