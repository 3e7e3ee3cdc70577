# MediaPipe Hands 0.10.21 (offline; its wheel ships the models), lifted to 3D with depth, MANO fitted.
name: mediapipe
min_detection_confidence: 0.3
min_tracking_confidence: 0.3
model_complexity: 1
mirrored_input: false   # MediaPipe's handedness assumes a mirrored (selfie) image; demo cameras are not
depth_window: 2         # px half-width of the depth median at each landmark
flesh: 0.01             # m, a joint lies this far behind the skin seen at its landmark
fit_iters: 200
max_spread: 0.08        # m: landmarks whose depth is this far from the hand's median see the background
