#!/usr/bin/env bash
# Re-split ../shared/device/stage.sh's two staging folders into four that each fit a device call beside
# the tracked files (a call carries 64 MiB in all; the tracked tree is ~28 MB since session 21, .whl/s1 and
# .whl/s2 are 48.7 and 49.2 MB): .whl/s1, .whl/s1b, .whl/s1c = the compressed warp.so in three parts of
# ~26 MB (two halves of 39 MB stopped fitting in session 22, at 67.2 of the 67.1 MB), .whl/s2 = every wheel,
# warp_lite and install.sh (~20 MB, room for .whl/s3 and .bench beside it). install.sh is patched to join
# the three parts; it copies .whl/s2 into /root/stage, where the three earlier calls left them. Idempotent.
# Calls (docs/gpu.md): [.whl/s1] `mkdir -p /root/stage && cp .whl/s1/* /root/stage/`; [.whl/s1b]
# `cp .whl/s1b/* /root/stage/`; [.whl/s1c] `cp .whl/s1c/* /root/stage/`;
# [.whl/s2, .whl/s3, .bench] `bash .whl/s2/install.sh && <script>`.
set -euo pipefail
cd "$(dirname "$0")/.."
W=.whl
[ -d "$W/s1" ] && [ -d "$W/s2" ] || { echo "restage: $W/s1 and $W/s2 missing: run bash ../shared/device/stage.sh first" >&2; exit 2; }
mkdir -p "$W/s1b"
[ -f "$W/s2/warp.so.xz.part01" ] && mv "$W/s2/warp.so.xz.part01" "$W/s1b/"
for f in "$W"/s1/*.whl; do [ -e "$f" ] && mv "$f" "$W/s2/"; done
[ -f "$W/s1/warp.so.xz.part00" ] && [ -f "$W/s1b/warp.so.xz.part01" ] || { echo "restage: a warp.so part is missing" >&2; exit 3; }
if [ ! -f "$W/s1c/warp.so.xz.part02" ]; then
  # rejoin the two halves and cut three parts into tmp3, marked complete, then move them; part02 goes last,
  # so a stop during the moves leaves tmp3 complete and the next run finishes the moves instead of rejoining
  # a third with a half
  mkdir -p "$W/s1c"
  if [ ! -f "$W/tmp3/complete" ]; then
    rm -rf "$W/tmp3" && mkdir "$W/tmp3"
    size=$(( $(stat -c %s "$W/s1/warp.so.xz.part00") + $(stat -c %s "$W/s1b/warp.so.xz.part01") ))
    cat "$W/s1/warp.so.xz.part00" "$W/s1b/warp.so.xz.part01" | split -d -a 2 -b $(( (size + 2) / 3 )) - "$W/tmp3/warp.so.xz.part"
    touch "$W/tmp3/complete"
  fi
  for move in part00:s1 part01:s1b part02:s1c; do
    f="$W/tmp3/warp.so.xz.${move%%:*}"
    [ -f "$f" ] && mv "$f" "$W/${move##*:}/"
  done
  rm -rf "$W/tmp3"
fi
# stage.sh's install.sh joins part00 and part01 only
sed -i 's/cat warp.so.xz.part00 warp.so.xz.part01 |/cat warp.so.xz.part00 warp.so.xz.part01 warp.so.xz.part02 |/' "$W/s2/install.sh"
grep -q 'part01 warp.so.xz.part02 |' "$W/s2/install.sh" || { echo "restage: could not patch $W/s2/install.sh" >&2; exit 4; }
du -sb "$W"/s1 "$W"/s1b "$W"/s1c "$W"/s2 | awk '{printf "%s %.1f MB\n", $2, $1/1e6}'
