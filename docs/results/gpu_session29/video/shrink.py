"""An eval rollout.mp4 made small enough for the tree (a GPU call carries the tree and a 19.8-MB staging part
under 64 MiB): every other frame at 480x360 (real time at 25 fps), and six frames as one 3x2 JPEG strip.

    python docs/results/gpu_session29/video/shrink.py <rollout.mp4> <out dir>   # -> rollout_success.mp4, frames.jpg
"""
import sys
from pathlib import Path

import cv2
import numpy as np

from demobot.utils.video import write_mp4

SIZE, STRIP = (480, 360), (320, 240)


def read_rgb(path: str) -> tuple[list, float]:
    cap, frames = cv2.VideoCapture(path), []
    ok, frame = cap.read()
    while ok:
        frames.append(cv2.cvtColor(frame, cv2.COLOR_BGR2RGB))
        ok, frame = cap.read()
    if not frames:
        sys.exit(f"{path}: no frames read")
    return frames, cap.get(cv2.CAP_PROP_FPS)


def main() -> None:
    src, out = sys.argv[1], Path(sys.argv[2])
    frames, fps = read_rgb(src)
    write_mp4((cv2.resize(f, SIZE, interpolation=cv2.INTER_AREA) for f in frames[::2]), out / "rollout_success.mp4", fps / 2)
    tiles = []
    for i in np.linspace(0, len(frames) - 1, 6).astype(int):
        tile = cv2.cvtColor(cv2.resize(frames[i], STRIP, interpolation=cv2.INTER_AREA), cv2.COLOR_RGB2BGR)
        cv2.putText(tile, f"t={i / fps:.2f}s", (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1)
        tiles.append(tile)
    strip = np.vstack([np.hstack(tiles[:3]), np.hstack(tiles[3:])])
    cv2.imwrite(str(out / "frames.jpg"), strip, [cv2.IMWRITE_JPEG_QUALITY, 85])


if __name__ == "__main__":
    main()
