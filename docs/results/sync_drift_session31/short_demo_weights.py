"""The alignment's weights on the tests' short sync demo (about 75 frames, every phase 0.2-0.6 s: a hand several
times faster than the full demo's): 3D joint error against the ground truth (mean over valid frames) and the
palm's turn-rate error (median |aligned - person's|, rad/s), per hand.

    python docs/results/sync_drift_session31/short_demo_weights.py   (from the repository root)
"""
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, "tests")
from conftest import short_demo, task_config  # noqa: E402

from demobot import plugin_loader  # noqa: E402
from demobot.hands.alignment import align_hand, depth_at_joints  # noqa: E402
from demobot.hands.keypoints import palm_turn_rate  # noqa: E402
from demobot.hands.mano import OpenSkeleton  # noqa: E402
from demobot.hands.synthetic import SyntheticHandEstimator  # noqa: E402
from demobot.tasks.registry import TASK  # noqa: E402

SETTINGS = [  # smooth_orientation, w_smooth, w_smooth_rot, w_accel
    (False, 10, 0, 0),  # before session 31
    (True, 10, 300, 0), (True, 300, 300, 0), (True, 10, 300, 300), (True, 10, 300, 1000)]


def main() -> None:
    plugin_loader.load_builtin()
    demo = short_demo(TASK.build(task_config("sync")), Path(tempfile.mkdtemp()) / "sync")
    gt = demo.ground_truth()
    print("side | smooth_orientation w_smooth w_smooth_rot w_accel | joint error (mm) | turn-rate error (rad/s)")
    for side in ("left", "right"):
        track = SyntheticHandEstimator(seed=0).estimate(demo)[side]
        layer, T_wc = OpenSkeleton(side), demo.camera.T_world_cam
        for so, w, wr, wa in SETTINGS:
            res = align_hand(track, layer, demo.camera.K, T_wc, depth=depth_at_joints(demo, track), w_smooth=w,
                             smooth_orientation=so, w_smooth_rot=wr, w_accel=wa)
            err = np.linalg.norm(res.joints3d - gt[f"{side}_joints3d"], axis=-1)[track.valid].mean()
            turn = np.abs(palm_turn_rate(res.joints3d, demo.fps) - palm_turn_rate(gt[f"{side}_joints3d"], demo.fps))
            print(f"{side} | {so} {w} {wr} {wa} | {1e3 * err:.2f} | {np.median(turn):.2f}", flush=True)


if __name__ == "__main__":
    main()
