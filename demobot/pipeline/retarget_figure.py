"""Report figure ``retarget_figure.png``: the retargeted robot hand beside the human hand.

For a few frames (the demo's grasp/lift/insert keyframes where it has them) and every robot hand, one 3D
panel: the human hand's 21 aligned MANO joints and bones (world frame), and overlaid on it the Allegro
hand as a skeleton of its link origins and fingertips, by pinocchio forward kinematics at the retargeted
joint angles and palm pose. The retargeter fits the robot to the human hand scaled about its wrist by
``scale`` (human -> robot size), so the robot skeleton is drawn scaled back about the human wrist by
``1 / scale``. Dashed lines join corresponding fingertips (thumb, index, middle, ring); the title gives
the retargeter's own per-finger tip error in mm (robot size: robot tip to scaled human tip).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from demobot.hands.keypoints import BONES

# Allegro fingers in the retargeter's fingertip order (thumb, index, middle, ring): first joint index
FINGERS = {"thumb": 12, "index": 0, "middle": 4, "ring": 8}
HUMAN_TIPS = [4, 8, 12, 16]
WRIST_OFFSET = (0.0, 0.0, -0.095)  # the retargeter's wrist point in palm_link (see retarget/hand_ik.py)
PREFERRED_KEYFRAMES = ("grasp", "lift", "insert")


def allegro_model(hand: str):
    """(pinocchio module, model with a free-flyer base) for an Allegro hand, as the retargeter builds it."""
    from demobot.retarget.hand_ik import FingertipIK

    return FingertipIK()._model(hand)


def allegro_skeleton(pin, model, data, q_hand: np.ndarray, base: np.ndarray):
    """Skeleton of the Allegro hand at joint angles ``q_hand`` (URDF order) and palm pose ``base`` (4x4).

    Returns (points [N,3] world, bones [(i, j)], tip indices into points: thumb, index, middle, ring).
    Points: the wrist point, the palm_link origin, then per finger its four link origins and its tip.
    """
    q = np.concatenate([pin.SE3ToXYZQUAT(pin.SE3(base[:3, :3], base[:3, 3])), np.asarray(q_hand, float)])
    pin.framesForwardKinematics(model, data, q)
    palm = data.oMf[model.getFrameId("palm_link")]
    pts, bones, tips = [palm.act(np.array(WRIST_OFFSET)), palm.translation.copy()], [(0, 1)], []
    for j0 in FINGERS.values():
        names = [f"link_{j0 + k}.0" for k in range(4)] + [f"link_{j0 + 3}.0_tip"]
        parent = 1
        for n in names:
            pts.append(data.oMf[model.getFrameId(n)].translation.copy())
            bones.append((parent, len(pts) - 1))
            parent = len(pts) - 1
        tips.append(parent)
    return np.array(pts), bones, tips


def pick_frames(demo, n_max: int = 4) -> list[int]:
    """The grasp/lift/insert keyframes where the demo has (at least 3 of) them, else up to ``n_max`` of its
    keyframes, evenly picked, else 3 evenly spaced frames."""
    kf = [k for k in demo.keyframes if 0 <= k.frame < demo.num_frames]
    chosen = [k for k in kf if k.label in PREFERRED_KEYFRAMES]
    frames = sorted({int(k.frame) for k in (chosen if len(chosen) >= 3 else kf)})
    if len(frames) > n_max:
        frames = [frames[i] for i in np.linspace(0, len(frames) - 1, n_max).round().astype(int)]
    return frames or np.linspace(0, demo.num_frames - 1, 3).astype(int).tolist()


def write_retarget_figure(path: Path, robots: list, joints: dict, arrays: dict, report: dict, frames: list) -> bool:
    """Draw ``retarget_figure.png``. ``robots``: (robot name, hand name) pairs; ``joints``: side -> [T,21,3];
    ``arrays`` holds ``hand_q_<robot>``, ``hand_base_<robot>`` and ``hand_tip_err_<robot>``; the scale is
    ``report["robots"][robot]["scale"]``. Returns False (writes nothing) where those are missing."""
    rows = [(r, h) for r, h in robots if f"hand_q_{r}" in arrays and h.replace("allegro_", "") in joints]
    if not rows or not frames:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    fig = plt.figure(figsize=(3.3 * len(frames), 3.4 * len(rows)))
    for i, (robot, hand) in enumerate(rows):
        pin, model = allegro_model(hand)
        data = model.createData()
        X = joints[hand.replace("allegro_", "")]
        scale = float(report.get("robots", {}).get(robot, {}).get("scale", 1.0))
        Q, B = arrays[f"hand_q_{robot}"], arrays[f"hand_base_{robot}"]
        err = arrays.get(f"hand_tip_err_{robot}")
        for j, f in enumerate(frames):
            ax = fig.add_subplot(len(rows), len(frames), i * len(frames) + j + 1, projection="3d")
            P, bones, tips = allegro_skeleton(pin, model, data, Q[f], B[f])
            P = X[f, 0] + (P - X[f, 0]) / scale  # robot size -> human size, about the human wrist
            ax.add_collection3d(Line3DCollection(X[f][np.array(BONES)], colors="tab:orange", linewidths=1.5))
            ax.add_collection3d(Line3DCollection(P[np.array(bones)], colors="tab:blue", linewidths=1.5))
            ax.add_collection3d(Line3DCollection(np.stack([X[f, HUMAN_TIPS], P[tips]], 1), colors="k",
                                                 linestyles="--", linewidths=0.8))
            ax.scatter(*np.concatenate([X[f], P]).T, c=["tab:orange"] * len(X[f]) + ["tab:blue"] * len(P), s=5)
            allp = np.concatenate([X[f], P])
            c, half = (allp.max(0) + allp.min(0)) / 2, (allp.max(0) - allp.min(0)).max() / 2 + 1e-3
            ax.set(xlim=(c[0] - half, c[0] + half), ylim=(c[1] - half, c[1] + half), zlim=(c[2] - half, c[2] + half))
            ax.set_box_aspect((1, 1, 1))
            ax.tick_params(labelsize=5, pad=0)
            ax.locator_params(nbins=3)
            ax.grid(False)
            tip = "" if err is None else "\ntip err T/I/M/R " + "/".join(f"{e * 1e3:.0f}" for e in err[f]) + " mm"
            ax.set_title(f"{robot} ({hand}) frame {f}{tip}", fontsize=7)
    fig.suptitle("orange: human hand (MANO joints); blue: retargeted Allegro (FK, scaled back by 1/scale); "
                 "dashed: fingertip pairs", fontsize=8)
    fig.subplots_adjust(left=0.02, right=0.98, bottom=0.03, top=0.88 if len(rows) == 1 else 0.92, wspace=0.1,
                        hspace=0.15)
    fig.savefig(path, dpi=70)
    plt.close(fig)
    return True
