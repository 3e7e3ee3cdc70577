"""How much the processed demo shakes where the person's hand does not: for each processed artifact, over the sync
demo's align segment (frames 151-210, where the synthetic person carries both objects slowly and the hands do not
turn), the median frame-to-frame turn rate of each aligned hand's palm frame (demobot.hands.keypoints.palm_axes)
and of the person's (ground truth), the median speed of the retargeted arm's 7 joints (the prior a_demo), and the
3D joint error against the ground truth over all frames (process_report.json), and the torque the actuator's
velocity feed-forward passes on from the prior: Kd |qd_demo| (Panda Kd, demobot/robots/urdf.py), its median over
the align's frames of the largest arm joint. A residual changes position targets only, so it can fight that torque only through the PD.

    python docs/results/sync_drift_session31/prior_jitter.py <demo folder> <processed folder>...
"""
import json
import sys
from pathlib import Path

import numpy as np

from demobot.hands.keypoints import palm_turn_rate
from demobot.robots.urdf import ARMS as ARM_SPECS

ALIGN = slice(151, 210)
ARMS = {"left": range(0, 7), "right": range(23, 30)}  # the sync scene's actuator order


def main() -> None:
    demo, arts = Path(sys.argv[1]), [Path(p) for p in sys.argv[2:]]
    gt = np.load(demo / "ground_truth.npz")
    fps = float(gt["fps"])
    kd = np.asarray(ARM_SPECS["panda"].kd)
    print("processed | hand: turn rate (rad/s; the person's) / arm speed (rad/s) / 3D joint error (mm) / "
          "feed-forward torque (Nm)")
    for art in arts:
        z = np.load(art / "processed.npz")
        rep = json.load(open(art / "process_report.json"))
        cells = []
        for side, ids in ARMS.items():
            est = np.median(palm_turn_rate(z[f"hand_joints_{side}"], fps)[ALIGN])
            person = np.median(palm_turn_rate(gt[f"{side}_joints3d"], fps)[ALIGN])
            qd = np.diff(z["q"][:, list(ids)], axis=0)[ALIGN] * fps  # [frames, 7] rad/s
            arm = np.median(np.linalg.norm(qd, axis=1))
            torque = np.median(np.abs(kd * qd).max(1))
            cells.append(f"{side}: {est:.2f} ({person:.2f}) / {arm:.2f} / {rep['hands'][side]['joint_err_after_mm']:.2f}"
                         f" / {torque:.0f}")
        print(f"{art.name} | " + " | ".join(cells))


if __name__ == "__main__":
    main()
