# Import FoundationPose's output: <demo>/<root>/<object>/ob_in_cam/<frame>.txt (4x4 object in camera, m).
name: foundationpose_import
root: foundationpose
masks:               # SAM-Track id masks: frames where the object's mask is (nearly) empty are invalid
  dir: null          # e.g. sam_track (relative to the demo folder); null = no import
  ids: {base: 1, peg: 2}   # object -> SAM-Track id
min_mask_pixels: 20  # fewer mask pixels than this: the object is not visible in the frame
