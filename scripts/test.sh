#!/usr/bin/env bash
# The test command: the fast set plus the tests that run each stage end to end on tiny inputs.
# The first run compiles MuJoCo Warp's CPU kernels (about a minute; cached in ~/.cache/warp).
set -euo pipefail
cd "$(dirname "$0")/.."
export MUJOCO_GL=${MUJOCO_GL:-egl}
exec "${PYTHON:-python3}" -m pytest -q "$@"
