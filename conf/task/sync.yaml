# Synchronous bimanual assembly (report sec. 4.1): both arms grasp the base and the peg and assemble
# them in mid-air. 5 sub-goals; the B_sync bonus rewards both hands reaching their goals together.
name: assembly
task_name: sync
# The arm bases are 0.9 m apart, as in async: at 0.6 m the left wrist (Panda joint 5) ran into its limit
# while the hand grasped the base's tab, and the arms gave way to each other during the assembly
# (docs/results/learning_log.md, session 4).
robots:
  - {name: left, arm: panda, hand: allegro_left, base_pos: [-0.55, 0.45, 0.0], base_yaw: 0.0}
  - {name: right, arm: panda, hand: allegro_right, base_pos: [-0.55, -0.45, 0.0], base_yaw: 0.0}
objects:
  # the base has a handle the left hand holds from above, so the hole stays free for the in-air insertion:
  # a low bar along +y (the tab) and, at its end, a 3x3x7 cm post. A side grasp of the 5-cm block put
  # Allegro's palm and the Panda wrist into the table; a long 5x18x5 cm tab (sessions 4-11) could not be
  # held at all: the thumb-to-fingers span ran along it, so nothing opposed across it, and 200 residuals
  # lifted it 28 mm at most (docs/results/sync_grasp_session11/). Thumb and fingers pinch the post across
  # its 3-cm side, as the right hand pinches the peg (docs/results/sync_grasp_session12/).
  - {name: base, shape: base_with_hole, hand: left, pos: [0.0, 0.06], yaw: 0.0,
     params: {size: [0.08, 0.08, 0.05], peg_radius: 0.012, clearance: 0.001, hole_depth: 0.04,
              tab: [0.03, 0.10, 0.015], post: [0.03, 0.03, 0.07]}}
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
    # the post from above like the peg, fingers level; the grasp point 1.5 cm below the post's top, since
    # with level fingers the Panda wrist sits about 3 cm above it (higher, link 7 lands on the post's top)
    base: {fingers: [1, 0, 0], palm: [0, 0, -1], point: [0.0, 0.125, 0.055]}
    peg: {fingers: [1, 0, 0], palm: [0, 0, -1], point: [0.0, 0.0, 0.07]}
  goals:
    align: {base: {pos: [0.02, 0.0, 1.00]}, peg: {relative_to: base, pos: [0.0, 0.0, 0.15]}}
    pre_insert: {base: {pos: [0.02, 0.0, 1.00]}, peg: {relative_to: base, pos: [0.0, 0.0, 0.07]}}
    insert: {base: {pos: [0.02, 0.0, 1.00]}, peg: {relative_to: base, pos: [0.0, 0.0, 0.012]}}
  camera: {width: 640, height: 480, fy: 600.0, pos: [1.05, 0.0, 1.60], look_at: [-0.10, 0.0, 0.95]}
