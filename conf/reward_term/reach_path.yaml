# r_reach on the way to the grasp: the palm to where the demo's palm is at this step of the reach, carried with the
# object (demobot/rewards/terms.py, ReachPath), in reach segments; r_reach keeps the lift and goal segments:
#   '+reward_term=[...,reach_path]' 'reward_term.reach.stages=[grasp_and_lift,goal]'
# Why: r_reach pays the distance to the grasp from a reach's first step, and async's right hand took the straight
# line at the residual's clip into the handle, which falls at a touch (docs/results/gpu_session41/).
reach_path:
  name: reach_path
  scale: 1.0
  stages: [reach]
  std: 0.1   # m: the path is followed to a few cm; reach's 0.3 is flat there
