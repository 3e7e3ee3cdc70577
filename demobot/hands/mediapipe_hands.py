"""``hand_estimator=mediapipe``: offline hand estimation with MediaPipe Hands (its wheel ships the models).

MediaPipe 0.10.21's legacy ``mp.solutions.hands`` finds up to two hands per frame and gives 21
landmarks in the same order as OpenPose. Its handedness labels assume a mirrored (selfie) image; a
demo camera is not mirrored, so "Left" is the person's right hand (``mirrored_input=False`` swaps).
Each landmark is lifted to 3D with the aligned depth image (median over a small window, pushed
``flesh`` behind the skin along the viewing ray; MediaPipe's relative depth where the depth image has
a hole), and the MANO layer is fitted to the 3D points (pose, orientation, translation; a pose
prior keeps fingers plausible). K_hat is the calibrated K, since the lift used it.
"""
from __future__ import annotations

import numpy as np
import torch
from tqdm import tqdm

from demobot.hands.keypoints import palm_axes
from demobot.hands.mano import OpenSkeleton, axis_angle_to_matrix
from demobot.hands.registry import HAND_ESTIMATOR
from demobot.hands.track import HandTrack


def _import_mediapipe():
    try:
        import mediapipe as mp
    except ImportError as e:
        from demobot.errors import ConfigError

        raise ConfigError(f"hand_estimator=mediapipe needs mediapipe 0.10.21 (scripts/install.sh installs it): {e}") from None
    return mp


def _fit_mano(X: np.ndarray, side: str, iters: int = 200, w_prior: float = 1e-3) -> tuple:
    """theta [N,45], R [N,3,3], t [N,3] of the open skeleton fitted to 3D keypoints X [N,21,3]."""
    layer = OpenSkeleton(side)
    f64 = dict(dtype=torch.float64)
    N = len(X)
    rest = layer(torch.zeros(1, 45, **f64), torch.zeros(1, 10, **f64), torch.eye(3, **f64)[None],
                 torch.zeros(1, 3, **f64))[0].numpy()
    R0 = np.stack([palm_axes(x) @ palm_axes(rest).T for x in X])
    Xt = torch.as_tensor(X, **f64)
    theta = torch.zeros(N, 45, **f64, requires_grad=True)
    rot = torch.zeros(N, 3, **f64, requires_grad=True)
    t = torch.as_tensor(X[:, 0], **f64).clone().requires_grad_(True)
    R0t = torch.as_tensor(R0, **f64)
    opt = torch.optim.Adam([theta, rot, t], lr=0.02)
    for _ in range(iters):
        opt.zero_grad()
        kp = layer(theta, torch.zeros(N, 10, **f64), axis_angle_to_matrix(rot) @ R0t, t)
        loss = ((kp - Xt) ** 2).sum(-1).mean() * 1e4 + w_prior * (theta ** 2).sum(-1).mean()
        loss.backward()
        opt.step()
    with torch.no_grad():
        return theta.numpy().copy(), (axis_angle_to_matrix(rot) @ R0t).numpy(), t.numpy().copy()


@HAND_ESTIMATOR.register("mediapipe")
class MediaPipeHands:
    def __init__(self, min_detection_confidence: float = 0.3, min_tracking_confidence: float = 0.3,
                 model_complexity: int = 1, mirrored_input: bool = False, depth_window: int = 2,
                 flesh: float = 0.01, fit_iters: int = 200, max_spread: float = 0.08):
        self.det, self.track, self.complexity = min_detection_confidence, min_tracking_confidence, model_complexity
        self.mirrored, self.win, self.flesh, self.fit_iters = mirrored_input, depth_window, flesh, fit_iters
        self.max_spread = max_spread

    def detect(self, demo) -> dict:
        """Per side: joints2d [T,21,2] px, rel_z [T,21] (MediaPipe's), score [T], found [T]."""
        mp = _import_mediapipe()
        T, W, H = demo.num_frames, demo.camera.width, demo.camera.height
        out = {s: {"joints2d": np.zeros((T, 21, 2)), "rel_z": np.zeros((T, 21)), "score": np.zeros(T),
                   "found": np.zeros(T, bool)} for s in ("left", "right")}
        with mp.solutions.hands.Hands(static_image_mode=False, max_num_hands=2, model_complexity=self.complexity,
                                      min_detection_confidence=self.det, min_tracking_confidence=self.track) as hands:
            last = {}  # side -> wrist pixel where it was last seen
            for i in tqdm(range(T), desc="mediapipe hands", unit="frame", disable=T < 30):
                res = hands.process(np.ascontiguousarray(demo.rgb(i)))
                dets = []
                for lm, hd in zip(res.multi_hand_landmarks or [], res.multi_handedness or []):
                    label = hd.classification[0].label.lower()
                    side = label if self.mirrored else {"left": "right", "right": "left"}[label]
                    pts = np.array([[p.x * W, p.y * H, p.z * W] for p in lm.landmark])
                    dets.append((side, hd.classification[0].score, pts))
                for side, score, pts in self._assign(dets, last):
                    o = out[side]
                    o["joints2d"][i], o["rel_z"][i], o["score"][i], o["found"][i] = pts[:, :2], pts[:, 2], score, True
                    last[side] = pts[0, :2]
        return out

    @staticmethod
    def _assign(dets, last):
        """Detections -> sides. MediaPipe's handedness flickers on a hand seen from above, so once a side
        has been seen, detections go to the side whose last wrist position is nearest (one per side)."""
        if not dets:
            return []
        if len(last) < 2:  # until both hands were seen, trust the labels (one detection per label)
            best = {}
            for side, score, pts in dets:
                if side not in best or best[side][1] < score:
                    best[side] = (side, score, pts)
            return list(best.values())
        sides = ["left", "right"]
        cost = lambda side, pts: np.linalg.norm(pts[0, :2] - last[side])
        if len(dets) == 1:
            _, score, pts = dets[0]
            return [(min(sides, key=lambda s: cost(s, pts)), score, pts)]
        a, b = dets[0], dets[1]
        keep = cost("left", a[2]) + cost("right", b[2]) <= cost("right", a[2]) + cost("left", b[2])
        return [("left", a[1], a[2]), ("right", b[1], b[2])] if keep else [("right", a[1], a[2]), ("left", b[1], b[2])]

    def lift(self, demo, d: dict) -> np.ndarray:
        """Camera-frame 3D keypoints [T,21,3] from the 2D joints and the depth images."""
        K = demo.camera.K
        T = demo.num_frames
        X = np.zeros((T, 21, 3))
        H, W = demo.camera.height, demo.camera.width
        for i in np.flatnonzero(d["found"]):
            depth = demo.depth(int(i))
            uv = d["joints2d"][i]
            z = np.zeros(21)
            for j, (u, v) in enumerate(np.round(uv).astype(int)):
                u0, u1 = np.clip([u - self.win, u + self.win + 1], 0, W)
                v0, v1 = np.clip([v - self.win, v + self.win + 1], 0, H)
                patch = depth[v0:v1, u0:u1]
                patch = patch[patch > 0]
                z[j] = np.median(patch) if patch.size else 0.0
            ok = z > 0
            if ok.any():  # a landmark near the hand's outline may see the table behind it
                ok &= np.abs(z - np.median(z[ok])) < self.max_spread
            if ok.any():  # holes: the wrist's depth plus MediaPipe's relative depth (in pixels of width)
                ref = np.median(z[ok] - d["rel_z"][i][ok] * z[ok] / K[0, 0])
                z = np.where(ok, z, ref + d["rel_z"][i] * ref / K[0, 0])
            rays = np.c_[(uv[:, 0] - K[0, 2]) / K[0, 0], (uv[:, 1] - K[1, 2]) / K[1, 1], np.ones(21)]
            X[i] = rays * z[:, None] + rays / np.linalg.norm(rays, axis=1, keepdims=True) * self.flesh
        return X

    def estimate(self, demo) -> dict[str, HandTrack]:
        det = self.detect(demo)
        tracks = {}
        for side, d in det.items():
            found = d["found"]
            if not found.any():
                continue
            T = demo.num_frames
            X = self.lift(demo, d)
            theta, R, t = np.zeros((T, 45)), np.tile(np.eye(3), (T, 1, 1)), np.zeros((T, 3))
            idx = np.flatnonzero(found)
            theta[idx], R[idx], t[idx] = _fit_mano(X[idx], side, self.fit_iters)
            tracks[side] = HandTrack(side=side, theta=theta, beta=np.zeros((T, 10)), R=R, t=t,
                                     K_hat=np.repeat(demo.camera.K[None], T, 0), joints2d=d["joints2d"], valid=found,
                                     conf=np.repeat(d["score"][:, None], 21, 1),
                                     info={"estimator": "mediapipe 0.10.21 hands + depth lift + MANO fit"})
        return tracks
