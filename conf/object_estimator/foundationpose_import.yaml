# Import FoundationPose's output: <demo>/<root>/<object>/ob_in_cam/<frame>.txt (4x4 object in camera, m).
name: foundationpose_import
root: foundationpose
