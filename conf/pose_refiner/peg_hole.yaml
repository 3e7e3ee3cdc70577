# Report sec. 3.1/4.2: peg-hole axis co-linearity + peg-hole endpoint loss where the task's
# `assembly` says the parts are assembled (demobot/objects/refine_peg_hole.py).
name: peg_hole
w_axis: 1.0e4
w_end: 1.0e4
w_data: 1.0
w_smooth: 10.0
iters: 300
lr: 0.01
