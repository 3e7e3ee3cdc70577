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
assembly: {peg: peg, hole: base, from: pre_insert, inserted: insert}  # where pose_refiner=peg_hole applies
# The synthetic demonstration (stage demo): where the person's hands start, how they hold each object
# (hand axes in the object frame, grasp point) and each goal segment's object poses.
demo:
  fps: 30
  durations: {start: 0.5, reach: 2.0, grasp_and_lift: 2.5, goal: 2.0, hold: 0.5}
  lift_height: 0.10
  hand_start: {left: [-0.12, 0.28, 1.00], right: [-0.12, -0.28, 1.00]}
  grasps:
    base: {fingers: [1, 0, 0], palm: [0, -1, 0], point: [0.0, 0.0, 0.025]}
    peg: {fingers: [1, 0, 0], palm: [0, 0, -1], point: [0.0, 0.0, 0.07]}
  goals:
    align: {base: {pos: [0.02, 0.06, 1.00]}, peg: {relative_to: base, pos: [0.0, 0.0, 0.15]}}
    pre_insert: {base: {pos: [0.02, 0.06, 1.00]}, peg: {relative_to: base, pos: [0.0, 0.0, 0.07]}}
    insert: {base: {pos: [0.02, 0.06, 1.00]}, peg: {relative_to: base, pos: [0.0, 0.0, 0.012]}}
  camera: {width: 640, height: 480, fy: 600.0, pos: [1.05, 0.0, 1.60], look_at: [-0.10, 0.0, 0.95]}
