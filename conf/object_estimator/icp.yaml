# Depth ICP against the known meshes (demobot/objects/icp.py), starting from the task's layout.
name: icp
stride: 2            # use every 2nd pixel of the depth image
mesh_points: 1500
inlier: 0.006        # m: a point this close to the mesh counts for the fitness
iters: 30
min_fitness: 0.6     # below this the object is lost in the frame (previous/predicted pose held)
min_points: 12
assign_radius: 0.03  # m: farther from every object's mesh, a point is background
table_margin: 0.004  # m above the table top
hand_radius: 0.02    # m around the aligned hand skeleton: the hand's flesh
seed: ${seed}
masks:               # SAM-Track id masks (demobot/objects/masks.py); dir null = no import
  dir: null          # e.g. sam_track: <demo>/sam_track/00000.png, relative to the demo folder (or absolute)
  ids: {base: 1, peg: 2}   # object -> SAM-Track id (pixel value; 0 = background)
mask_radius: 0.05    # m: masked points farther than this from the predicted mesh are dropped
mask_erode: 0        # px to erode each mask by (against bleeding edges); eroding the outline costs accuracy
