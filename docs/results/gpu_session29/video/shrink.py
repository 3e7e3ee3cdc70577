"""An eval rollout.mp4 made small enough for the tree (a GPU call carries the tree and a 19.8-MB staging part
under 64 MiB): every other frame at 480x360, real time at half the frame rate. The frame strip beside it comes
from scripts/video_strip.py.

    python docs/results/gpu_session29/video/shrink.py <rollout.mp4> <out.mp4>
"""
import sys

import cv2

from demobot.utils.video import write_mp4

SIZE = (480, 360)


def frames_rgb(cap: cv2.VideoCapture):
    ok, frame = cap.read()
    while ok:
        yield cv2.cvtColor(frame, cv2.COLOR_BGR2RGB)
        ok, frame = cap.read()


def main() -> None:
    src, out = sys.argv[1], sys.argv[2]
    cap = cv2.VideoCapture(src)
    fps = cap.get(cv2.CAP_PROP_FPS)
    every_other = (f for i, f in enumerate(frames_rgb(cap)) if i % 2 == 0)
    write_mp4((cv2.resize(f, SIZE, interpolation=cv2.INTER_AREA) for f in every_other), out, fps / 2)


if __name__ == "__main__":
    main()
