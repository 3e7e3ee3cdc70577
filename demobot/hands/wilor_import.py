"""``hand_estimator=wilor_import``: read the per-frame output of WiLoR (or HaMeR through the same wrapper).

Expected on disk: ``<demo>/<root>/<frame>.pkl``, one pickle per frame holding the list that
``wilor_mini``'s ``WiLorHandPose3dEstimationPipeline.predict(rgb)`` returns, one dict per detected hand:

    {"hand_bbox": [4], "is_right": 0.0 | 1.0,
     "wilor_preds": {"global_orient": (1,1,3) axis-angle, "hand_pose": (1,15,3) axis-angle, "betas": (1,10),
                     "pred_cam_t_full": (1,3) m, "scaled_focal_length": float,
                     "pred_keypoints_2d": (1,21,2) px in the full image, ...}}

i.e. what ``pickle.dump(pipe.predict(rgb), f)`` writes. The estimator's intrinsics K_hat are its
``scaled_focal_length`` with the principal point at the image centre; ``pred_cam_t_full`` is the MANO
translation in that camera. Left hands are taken as the pipeline returns them (un-mirrored). A frame
without a file or without a hand of a side is a missed frame; two hands of one side keep the larger box.
"""
from __future__ import annotations

import pickle

import numpy as np
from scipy.spatial.transform import Rotation

from demobot.demo.format import FRAME_NAME, DemoError
from demobot.hands.registry import HAND_ESTIMATOR
from demobot.hands.track import HandTrack


def _arr(preds: dict, key: str, shape, path) -> np.ndarray:
    if key not in preds:
        raise DemoError(f"{path}: wilor_preds has no '{key}' (is this wilor_mini's predict() output?)")
    a = np.asarray(preds[key], dtype=float)
    if a.size != int(np.prod(shape)) or not np.isfinite(a).all():
        raise DemoError(f"{path}: wilor_preds['{key}'] should hold {shape} finite numbers, got shape {a.shape}")
    return a.reshape(shape)


@HAND_ESTIMATOR.register("wilor_import")
class WiLoRImport:
    def __init__(self, root: str = "wilor"):
        self.root = root

    def estimate(self, demo) -> dict[str, HandTrack]:
        folder = demo.root / self.root
        if not folder.is_dir():
            raise DemoError(f"{folder}: WiLoR output folder not found (hand_estimator.root={self.root})")
        T, W, H = demo.num_frames, demo.camera.width, demo.camera.height
        acc = {s: {"theta": np.zeros((T, 45)), "beta": np.zeros((T, 10)), "R": np.tile(np.eye(3), (T, 1, 1)),
                   "t": np.zeros((T, 3)), "K": np.tile(np.eye(3), (T, 1, 1)), "j2d": np.zeros((T, 21, 2)),
                   "valid": np.zeros(T, bool), "area": np.zeros(T)} for s in ("left", "right")}
        for i in range(T):
            path = folder / FRAME_NAME.format(i).replace(".png", ".pkl")
            if not path.exists():
                continue
            try:
                hands = pickle.loads(path.read_bytes())
            except (pickle.UnpicklingError, EOFError, AttributeError, ModuleNotFoundError) as e:
                raise DemoError(f"{path}: cannot be read as WiLoR output ({type(e).__name__}: {e})") from None
            if not isinstance(hands, (list, tuple)):
                raise DemoError(f"{path}: expected the list of hands that predict() returns, got {type(hands).__name__}")
            for h in hands:
                side = "right" if float(h.get("is_right", 0)) > 0.5 else "left"
                box = np.asarray(h.get("hand_bbox", [0, 0, 0, 0]), float).reshape(-1)
                area = float(max(box[2] - box[0], 0) * max(box[3] - box[1], 0)) if box.size == 4 else 0.0
                a = acc[side]
                if a["valid"][i] and a["area"][i] >= area:
                    continue
                p = h.get("wilor_preds")
                if not isinstance(p, dict):
                    raise DemoError(f"{path}: a hand without 'wilor_preds'")
                f = float(_arr(p, "scaled_focal_length", (1,), path)[0])
                a["theta"][i] = _arr(p, "hand_pose", (45,), path)
                a["beta"][i] = _arr(p, "betas", (10,), path)
                a["R"][i] = Rotation.from_rotvec(_arr(p, "global_orient", (3,), path)).as_matrix()
                a["t"][i] = _arr(p, "pred_cam_t_full", (3,), path)
                a["K"][i] = [[f, 0, W / 2], [0, f, H / 2], [0, 0, 1]]
                a["j2d"][i] = _arr(p, "pred_keypoints_2d", (21, 2), path)
                a["valid"][i], a["area"][i] = True, area
        tracks = {}
        for side, a in acc.items():
            if a["valid"].any():
                tracks[side] = HandTrack(side=side, theta=a["theta"], beta=a["beta"], R=a["R"], t=a["t"], K_hat=a["K"],
                                         joints2d=a["j2d"], valid=a["valid"],
                                         info={"estimator": f"WiLoR output imported from {folder}"})
        if not tracks:
            raise DemoError(f"{folder}: no hand in any of the {T} frames")
        return tracks
