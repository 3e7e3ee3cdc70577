# Asynchronous bimanual assembly (report sec. 4.1): the left arm places the base, then the right arm
# inserts the handle into it. 11 sub-goals; entering the right arm's phase is the "switch phase".
name: assembly
task_name: async
# The arm bases are 0.9 m apart (sync: 0.6): the two arms share the workspace between the objects, and at
# 0.6 m the arm IK gave up to 170 mm of palm error there to keep them apart (docs/results/learning_log.md).
robots:
  - {name: left, arm: panda, hand: allegro_left, base_pos: [-0.55, 0.45, 0.0], base_yaw: 0.0}
  - {name: right, arm: panda, hand: allegro_right, base_pos: [-0.55, -0.45, 0.0], base_yaw: 0.0}
objects:
  - {name: base, shape: base_with_hole, hand: left, pos: [0.05, 0.20], yaw: 0.0,
     params: {size: [0.08, 0.08, 0.05], peg_radius: 0.012, clearance: 0.001, hole_depth: 0.04}}
  - {name: handle, shape: handle, hand: right, pos: [0.05, -0.20], yaw: 1.5708,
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
assembly: {peg: handle, hole: base, from: pre_insert, inserted: insert}  # where pose_refiner=peg_hole applies
switch_segment: 5
demo:
  fps: 30
  durations: {start: 0.5, reach: 2.0, grasp_and_lift: 2.5, goal: 2.0, hold: 0.5}
  lift_height: 0.10
  hand_start: {left: [-0.12, 0.28, 1.00], right: [-0.12, -0.28, 1.00]}
  grasps:
    # pitched 30 deg down: Allegro's fingers run along the Panda flange, so with level fingers the wrist
    # sits at the palm's height, in the table for a 5-cm block
    base: {fingers: [0.87, 0, -0.5], palm: [-0.5, 0, -0.87], point: [0.0, 0.0, 0.04]}
    handle: {fingers: [1, 0, 0], palm: [0, 0, -1], point: [0.0, 0.0, 0.095]}
  goals:
    carry_base: {base: {pos: [0.05, 0.10, 0.90]}}
    place_base: {base: {pos: [0.05, 0.02, 0.7502]}}
    carry_handle: {handle: {pos: [0.05, -0.06, 0.95], rpy: [0.0, 0.0, 1.5708]}}
    align: {handle: {relative_to: base, pos: [0.0, 0.0, 0.15], rpy: [0.0, 0.0, 1.5708]}}
    pre_insert: {handle: {relative_to: base, pos: [0.0, 0.0, 0.07], rpy: [0.0, 0.0, 1.5708]}}
    insert: {handle: {relative_to: base, pos: [0.0, 0.0, 0.012], rpy: [0.0, 0.0, 1.5708]}}
  camera: {width: 640, height: 480, fy: 600.0, pos: [1.05, 0.0, 1.60], look_at: [-0.10, 0.0, 0.95]}
