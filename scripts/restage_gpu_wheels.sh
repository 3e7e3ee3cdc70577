#!/usr/bin/env bash
# Re-split ../shared/device/stage.sh's two staging folders into three that each fit a device call beside
# the tracked files (a call carries 64 MiB in all; the tracked tree is ~18 MB, .whl/s1 and .whl/s2 are
# 48.7 and 49.2 MB): .whl/s1 = warp.so.xz.part00, .whl/s1b = warp.so.xz.part01, .whl/s2 = every wheel,
# warp_lite and install.sh (~20 MB, room for .whl/s3 and .bench beside it). install.sh is unchanged: it
# copies .whl/s2 into /root/stage, where the two earlier calls left the two parts. Idempotent.
# Calls (docs/gpu.md): [.whl/s1] `mkdir -p /root/stage && cp .whl/s1/* /root/stage/`; [.whl/s1b]
# `cp .whl/s1b/* /root/stage/`; [.whl/s2, .whl/s3, .bench] `bash .whl/s2/install.sh && <script>`.
set -euo pipefail
cd "$(dirname "$0")/.."
W=.whl
[ -d "$W/s1" ] && [ -d "$W/s2" ] || { echo "restage: $W/s1 and $W/s2 missing: run bash ../shared/device/stage.sh first" >&2; exit 2; }
mkdir -p "$W/s1b"
[ -f "$W/s2/warp.so.xz.part01" ] && mv "$W/s2/warp.so.xz.part01" "$W/s1b/"
for f in "$W"/s1/*.whl; do [ -e "$f" ] && mv "$f" "$W/s2/"; done
[ -f "$W/s1/warp.so.xz.part00" ] && [ -f "$W/s1b/warp.so.xz.part01" ] || { echo "restage: a warp.so part is missing" >&2; exit 3; }
du -sb "$W"/s1 "$W"/s1b "$W"/s2 | awk '{printf "%s %.1f MB\n", $2, $1/1e6}'
