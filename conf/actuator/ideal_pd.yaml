# Ideal PD position control on a perfect torque source (gains per joint in demobot/robots/urdf.py).
name: ideal_pd
kp_scale: 1.0
kd_scale: 1.0
