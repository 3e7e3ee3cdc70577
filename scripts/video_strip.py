"""A row of evenly spaced frames from a rollout video, each labelled with its time, as one PNG (a picture of an
eval's rollout.mp4 for a README).

    python scripts/video_strip.py <rollout.mp4> <strip.png> [--frames 6] [--width 320]
"""
import argparse
import sys

import cv2
import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("video")
    ap.add_argument("out")
    ap.add_argument("--frames", type=int, default=6)
    ap.add_argument("--width", type=int, default=320, help="pixels per frame in the strip")
    a = ap.parse_args()
    cap = cv2.VideoCapture(a.video)
    n, fps = int(cap.get(cv2.CAP_PROP_FRAME_COUNT)), cap.get(cv2.CAP_PROP_FPS) or 30.0
    if n <= 0:
        sys.exit(f"video_strip: {a.video}: no frames (not a video, or unreadable)")
    tiles = []
    for i in np.linspace(0, n - 1, a.frames).round().astype(int):
        cap.set(cv2.CAP_PROP_POS_FRAMES, int(i))
        ok, frame = cap.read()
        if not ok:
            sys.exit(f"video_strip: {a.video}: frame {i} of {n} could not be read")
        h = round(frame.shape[0] * a.width / frame.shape[1])
        tile = cv2.resize(frame, (a.width, h), interpolation=cv2.INTER_AREA)
        cv2.putText(tile, f"t = {i / fps:.1f} s", (8, 24), cv2.FONT_HERSHEY_SIMPLEX, 0.7, (255, 255, 255), 2)
        tiles.append(tile)
    if not cv2.imwrite(a.out, np.hstack(tiles)):
        sys.exit(f"video_strip: could not write {a.out}")
    print(f"{a.out}: {len(tiles)} frames of {n} ({n / fps:.1f} s)")


if __name__ == "__main__":
    main()
