#!/usr/bin/env bash
# Re-split ../shared/device/stage.sh's two staging folders into folders that each fit a device call beside
# the tracked files (a call carries 64 MiB in all, tar headers included): .whl/s1, .whl/s1b, .whl/s1c,
# .whl/s1d = the compressed warp.so (~78 MB) in four parts of ~19.5 MB, .whl/s2 = every wheel, warp_lite and
# install.sh (~20 MB, room for .whl/s3 and .bench beside it). Why four: two halves of 39 MB stopped fitting
# in session 22 (67.2 of 67.1 MB), three thirds of 26 MB in session 25 (the tracked tree had grown to
# 40.6 MB with the policy files). install.sh is patched to join every part in order; it copies .whl/s2 into
# /root/stage, where the earlier calls left the parts. Idempotent, and it re-splits an older checkout's
# halves or thirds.
# Calls (docs/gpu.md): [.whl/s1] `mkdir -p /root/stage && cp .whl/s1/* /root/stage/`; [.whl/s1b], [.whl/s1c],
# [.whl/s1d] `cp .whl/s1X/* /root/stage/`; [.whl/s2, .whl/s3, .bench] `bash .whl/s2/install.sh && <script>`.
set -euo pipefail
cd "$(dirname "$0")/.."
W=.whl
DIRS=(s1 s1b s1c s1d)
[ -d "$W/s1" ] && [ -d "$W/s2" ] || { echo "restage: $W/s1 and $W/s2 missing: run bash ../shared/device/stage.sh first" >&2; exit 2; }
for f in "$W"/s1/*.whl; do [ -e "$f" ] && mv "$f" "$W/s2/"; done
# stage.sh leaves part01 in s2; older re-splits left parts in s1b, s1c
[ -f "$W/s2/warp.so.xz.part01" ] && mkdir -p "$W/s1b" && mv "$W/s2/warp.so.xz.part01" "$W/s1b/"
if [ ! -f "$W/s1d/warp.so.xz.part03" ]; then
  # join what is there in part order and cut four parts into tmp4, marked complete, then move them; a stop
  # during the moves leaves tmp4 complete and the next run finishes the moves instead of rejoining a mix
  if [ ! -f "$W/tmp4/complete" ]; then
    mapfile -t parts < <(ls "$W"/s1*/warp.so.xz.part* | awk -F'part' '{print $NF" "$0}' | sort -n | cut -d' ' -f2)
    [ "${#parts[@]}" -ge 2 ] || { echo "restage: fewer than two warp.so parts under $W/s1*" >&2; exit 3; }
    rm -rf "$W/tmp4" && mkdir "$W/tmp4"
    size=$(cat "${parts[@]}" | wc -c)
    cat "${parts[@]}" | split -d -a 2 -b $(( (size + 3) / 4 )) - "$W/tmp4/warp.so.xz.part"
    touch "$W/tmp4/complete"
    rm -f "${parts[@]}"
  fi
  for i in 0 1 2 3; do
    mkdir -p "$W/${DIRS[$i]}"
    f="$W/tmp4/warp.so.xz.part0$i"
    [ -f "$f" ] && mv "$f" "$W/${DIRS[$i]}/"
  done
  rm -rf "$W/tmp4"
fi
# stage.sh's install.sh joins part00 and part01 only (an older re-split: part00-part02)
sed -i -E 's/cat warp\.so\.xz\.part00 warp\.so\.xz\.part01( warp\.so\.xz\.part02)? \|/cat warp.so.xz.part00 warp.so.xz.part01 warp.so.xz.part02 warp.so.xz.part03 |/' "$W/s2/install.sh"
grep -q 'part02 warp.so.xz.part03 |' "$W/s2/install.sh" || { echo "restage: could not patch $W/s2/install.sh" >&2; exit 4; }
du -sb "$W"/s1 "$W"/s1b "$W"/s1c "$W"/s1d "$W"/s2 | awk '{printf "%s %.1f MB\n", $2, $1/1e6}'
