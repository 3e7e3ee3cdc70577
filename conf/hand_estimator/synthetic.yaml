# TEST INSTRUMENT, not an estimator: the synthetic demo's ground truth through a stated error model
# (demobot/hands/synthetic.py), so that alignment, retargeting and IK can be measured.
name: synthetic
focal_scale: 1.25     # the estimator's focal length is this times the calibrated one
theta_noise: 0.05     # rad, per joint axis-angle component
rot_noise: 0.05       # rad, global orientation
beta_noise: 0.2
pixel_noise: 2.0      # px, 2D joints
min_visible: 8        # fewer visible joints: the hand is missed in that frame
drop_rate: 0.02       # and missed in this fraction of frames at random
seed: ${seed}
