"""scripts/video_strip.py: a strip of N frames at the asked width, each the right frame of the video, and an
error line naming a file that is not a video, with no strip written."""
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "video_strip.py"


def _video(path: Path, frames: int) -> None:
    out = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), 10.0, (64, 48))
    for i in range(frames):  # frame i is a flat grey of level 20 i
        out.write(np.full((48, 64, 3), 20 * i, dtype=np.uint8))
    out.release()


def test_strip_has_the_frames_at_the_width_and_in_order(tmp_path):
    _video(tmp_path / "v.mp4", 11)
    res = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path / "v.mp4"), str(tmp_path / "s.png"),
                          "--frames", "3", "--width", "320"], capture_output=True, text=True, check=True)
    assert "3 frames of 11" in res.stdout
    strip = cv2.imread(str(tmp_path / "s.png"))
    assert strip.shape == (240, 960, 3)
    # frames 0, 5, 10: greys 0, 100, 200 (read below the time label, which is drawn at the top)
    levels = [float(strip[60:, k * 320:(k + 1) * 320].mean()) for k in range(3)]
    assert abs(levels[0] - 0) < 8 and abs(levels[1] - 100) < 8 and abs(levels[2] - 200) < 8


def test_a_file_that_is_not_a_video_is_an_error_naming_it(tmp_path):
    bad = tmp_path / "not_a_video.mp4"
    bad.write_text("hello")
    res = subprocess.run([sys.executable, str(SCRIPT), str(bad), str(tmp_path / "s.png")], capture_output=True, text=True)
    assert res.returncode != 0
    assert str(bad) in res.stderr.strip().splitlines()[-1]  # (the lines before it are ffmpeg's own)
    assert not (tmp_path / "s.png").exists()
