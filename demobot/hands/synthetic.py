"""``hand_estimator=synthetic``: a TEST INSTRUMENT, not an estimator.

It reads the synthetic demo's ground truth and corrupts it with a stated error model, so that the
later stages (alignment, retargeting, IK) can be measured against the truth:
- the estimator's intrinsics K_hat have focal length ``focal_scale`` x the true one, and its 3D hand
  sits at the depth that reproduces the true 2D projection under K_hat (what a monocular estimator
  with a wrong focal length does), i.e. t_z scaled by ``focal_scale`` (pixels kept to first order);
- pose noise: N(0, ``theta_noise``) rad on each joint axis-angle, N(0, ``rot_noise``) rad on the
  global orientation, N(0, ``beta_noise``) on the first two shape coefficients;
- 2D joints: truth + N(0, ``pixel_noise``) px;
- missed frames: a hand with fewer than ``min_visible`` visible joints is not found, nor is it in a
  fraction ``drop_rate`` of frames drawn at random.
Deterministic for a given ``seed``. It refuses demos without ground truth.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from demobot.demo.format import DemoError
from demobot.hands.registry import HAND_ESTIMATOR
from demobot.hands.track import HandTrack


@HAND_ESTIMATOR.register("synthetic")
class SyntheticHandEstimator:
    def __init__(self, focal_scale: float = 1.25, theta_noise: float = 0.05, rot_noise: float = 0.05,
                 beta_noise: float = 0.2, pixel_noise: float = 2.0, min_visible: int = 8, drop_rate: float = 0.02,
                 seed: int = 0):
        self.focal_scale, self.theta_noise, self.rot_noise = focal_scale, theta_noise, rot_noise
        self.beta_noise, self.pixel_noise, self.min_visible = beta_noise, pixel_noise, min_visible
        self.drop_rate, self.seed = drop_rate, seed

    def estimate(self, demo) -> dict[str, HandTrack]:
        gt = demo.ground_truth()
        if gt is None:
            raise DemoError(f"{demo.root}: hand_estimator=synthetic needs ground_truth.npz (a synthetic demo)")
        rng = np.random.default_rng(self.seed)
        K = demo.camera.K
        T_cw = np.linalg.inv(demo.camera.T_world_cam)
        K_hat = K.copy()
        K_hat[0, 0] *= self.focal_scale
        K_hat[1, 1] *= self.focal_scale
        tracks = {}
        for side in ("left", "right"):
            if f"{side}_theta" not in gt:
                continue
            T = len(gt[f"{side}_theta"])
            R_cam = T_cw[:3, :3] @ gt[f"{side}_R"]
            t_cam = gt[f"{side}_t"] @ T_cw[:3, :3].T + T_cw[:3, 3]
            noise = Rotation.from_rotvec(rng.normal(0, self.rot_noise, (T, 3))).as_matrix()
            t_hat = t_cam.copy()
            t_hat[:, 2] *= self.focal_scale  # f_hat X / (s Z) = f X / Z: the same image through K_hat
            beta = np.zeros((T, 10))
            beta[:, :2] = gt[f"{side}_beta"][:2] + rng.normal(0, self.beta_noise, 2)
            valid = (gt[f"{side}_visible"].sum(1) >= self.min_visible) & (rng.random(T) >= self.drop_rate)
            tracks[side] = HandTrack(
                side=side, theta=gt[f"{side}_theta"] + rng.normal(0, self.theta_noise, (T, 45)), beta=beta,
                R=noise @ R_cam, t=t_hat, K_hat=np.repeat(K_hat[None], T, 0),
                joints2d=gt[f"{side}_joints2d"] + rng.normal(0, self.pixel_noise, (T, 21, 2)), valid=valid,
                conf=gt[f"{side}_visible"].astype(float) * 0.8 + 0.2,
                info={"estimator": "synthetic (test instrument: ground truth + stated error model)"})
        return tracks
