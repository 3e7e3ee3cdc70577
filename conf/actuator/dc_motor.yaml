# The report's randomized DC-motor actuation model (sec. 4.2), resampled per joint per episode.
name: dc_motor
kp_scale: 1.0
kd_scale: 1.0
gain_range: [0.9, 1.1]      # alpha_p, alpha_d
bias_range: [-0.1, 0.1]     # b, rad
nu_range: [0.3333333, 0.6666667]  # normalised speed where torque saturation begins
strength_range: [0.9, 1.1]  # gamma
