#!/usr/bin/env bash
# Install DemoBot and its dependencies on a fresh Linux machine (Python >= 3.10).
# torch: these machines hold a CPU build of 2.13.0 that pip takes from local disk; installing it first
# keeps the project's torch range from pulling a multi-GB CUDA build.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
  # EGL on Mesa for offscreen MuJoCo rendering (MUJOCO_GL=egl); harmless where already present.
  (apt-get update -qq && apt-get install -y -qq libegl1 libegl-mesa0 libgl1-mesa-dri >/dev/null) \
    || echo "install.sh: apt-get failed; offscreen rendering may be unavailable" >&2
  # libusb for pyrealsense2 (RealSense recordings: demobot.demo.realsense_import), which will not import without it.
  apt-get install -y -qq libusb-1.0-0 >/dev/null || echo "install.sh: libusb-1.0-0 not installed; pyrealsense2 will not import" >&2
fi
"$PY" -m pip install -q --upgrade pip
"$PY" -c "import torch" 2>/dev/null || "$PY" -m pip install -q "torch==2.13.0"
"$PY" -m pip install -q -e ".[test]"
# MediaPipe 0.10.21 is the last release whose wheel ships the hand models. It declares numpy<2 but runs
# with numpy 2, so it goes in without its declared dependencies, plus the few it imports.
"$PY" -m pip install -q --no-deps "mediapipe==0.10.21"
"$PY" -m pip install -q absl-py attrs flatbuffers
# Optional: importing RealSense recordings. 2.55.1.6486 reads the ROS 1 .bag files of the RealSense Viewer and
# rs.recorder and aligns depth exactly (2.59's rs.align left rows and columns of holes in our tests); .db3 (ROS 2) recordings
# need a newer pyrealsense2. No wheel for this platform is not fatal: only the importer needs it.
"$PY" -m pip install -q "pyrealsense2==2.55.1.6486" \
  || echo "install.sh: pyrealsense2 not installed; demobot.demo.realsense_import will be unavailable" >&2
echo "install.sh: DemoBot installed"
