"""Alignment (report eq. 1): re-fit each hand's MANO parameters to the calibrated camera.

The estimator's 3D hand is defined under its own intrinsics K_hat. Starting from it, with the depth
first rescaled by f/f_hat (the analytic part of the correction), we minimise over all frames jointly

    sum_t sum_j c_tj rho(|| pi(K, MANO(theta_t, beta, R_t, t_t))_j - J2d_tj ||)       (eq. 1)
    + w_prior  sum_t ||theta_t - theta_hat_t||^2          (stay near the estimated articulation)
    + w_smooth sum_t ||x_t - x_{t-1}||^2                   (temporal smoothness of theta and t)
    + w_smooth_rot sum_t ||R_t - R_{t-1}||_F^2 / 2            (... and of the orientation R_t)
    + w_accel sum_t ||x_{t+1} - 2 x_t + x_{t-1}||^2       (their second differences, x = theta, t, R_t)

with rho the Geman-McClure robust loss (scale ``robust_px``) and beta shared by all frames. A 2D fit
leaves each hand's depth along the viewing ray loosely determined, so where the demo has depth we add

    + w_depth sum_tj rho(Z_tj - (D_t(J2d_tj) + flesh))                               (RGB-D term)

the depth image read at the detected joints, a joint lying ``flesh`` behind the skin it is seen on. Frames
where the estimator found no hand are filled by interpolation between their valid neighbours (slerp
for R) and reported. The result is returned in the world frame.

``smooth_orientation=False`` is the alignment before session 31: the correction to R_t smoothed instead of R_t
(which keeps the estimator's orientation noise) and no second differences. The processed demo every GPU policy up
to session 31 trained on was made so (``scripts/stage_gpu.sh`` builds it that way). Measured on the synthetic sync
demo against its ground truth (docs/results/sync_drift_session31/): 3D joint error 5.2 -> 3.0 mm, the retargeted
arm's speed in the align 1.9 -> 0.4 rad/s (left) where the person's hand barely moves.
"""
from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
import torch
from scipy.spatial.transform import Rotation, Slerp

from demobot.hands.mano import HandLayer
from demobot.hands.track import HandTrack


@dataclass
class AlignmentResult:
    track: HandTrack  # world frame
    joints3d: np.ndarray  # [T,21,3] world
    interpolated: np.ndarray  # [T] bool: frames filled between valid neighbours
    reprojection_px: float  # median over valid frames and joints after the fit
    iterations: int


def _interpolate(track: HandTrack) -> tuple[HandTrack, np.ndarray]:
    valid = track.valid
    if not valid.any():
        raise ValueError(f"hand '{track.side}': the estimator found it in no frame")
    T = len(valid)
    idx = np.flatnonzero(valid)
    frames = np.arange(T)
    fill = ~valid
    out = {}
    for name in ("theta", "beta", "t"):
        a = getattr(track, name).reshape(T, -1)
        out[name] = np.stack([np.interp(frames, idx, a[idx, k]) for k in range(a.shape[1])], 1).reshape(
            getattr(track, name).shape)
    if len(idx) > 1:
        slerp = Slerp(idx, Rotation.from_matrix(track.R[idx]))
        R = slerp(np.clip(frames, idx[0], idx[-1])).as_matrix()
    else:
        R = np.repeat(track.R[idx[:1]], T, 0)
    return HandTrack(side=track.side, theta=out["theta"], beta=out["beta"], R=R, t=out["t"], K_hat=track.K_hat,
                     joints2d=track.joints2d.copy(), valid=valid, conf=track.conf, frame=track.frame, info=dict(track.info)), fill


def _gmof(r2: torch.Tensor, sigma: float) -> torch.Tensor:
    return r2 / (r2 + sigma ** 2) * sigma ** 2


def depth_at_joints(demo, track: HandTrack) -> np.ndarray:
    """The demo's depth (m) at each detected 2D joint [T,21]; 0 where invalid or outside the image."""
    return depths_at_joints(demo, [track])[0]


def depths_at_joints(demo, tracks: list[HandTrack]) -> list[np.ndarray]:
    """:func:`depth_at_joints` of several hands, each depth image read once for all of them."""
    out = [np.zeros(tr.joints2d.shape[:2]) for tr in tracks]
    W, H = demo.camera.width, demo.camera.height
    frames = np.flatnonzero(np.any([tr.valid for tr in tracks], axis=0))
    for f in frames:
        d = demo.depth(int(f))
        for tr, o in zip(tracks, out):
            if not tr.valid[f]:
                continue
            uv = np.round(tr.joints2d[f]).astype(int)
            inside = (uv[:, 0] >= 0) & (uv[:, 0] < W) & (uv[:, 1] >= 0) & (uv[:, 1] < H)
            o[f, inside] = d[uv[inside, 1], uv[inside, 0]]
    return out


def align_hand(track: HandTrack, layer: HandLayer, K: np.ndarray, T_world_cam: np.ndarray, iters: int = 300,
               lr: float = 0.01, w_prior: float = 1.0, w_smooth: float = 10.0, robust_px: float = 20.0,
               depth: np.ndarray | None = None, w_depth: float = 1000.0, flesh: float = 0.01,
               robust_m: float = 0.03, smooth_orientation: bool = True, w_smooth_rot: float = 300.0,
               w_accel: float = 300.0) -> AlignmentResult:
    track, filled = _interpolate(track)
    T = len(track)
    f64 = dict(dtype=torch.float64)
    K_t = torch.as_tensor(K, **f64)
    # the analytic part: a hand seen through K_hat at depth z appears, through K, at z * f / f_hat
    scale = K[1, 1] / track.K_hat[:, 1, 1]
    t0 = track.t.copy()
    t0[:, 2] *= scale
    theta_hat = torch.as_tensor(track.theta, **f64)
    theta = theta_hat.clone().requires_grad_(True)
    beta = torch.as_tensor(np.median(track.beta[track.valid], 0), **f64).requires_grad_(True)
    rot = torch.zeros(T, 3, **f64, requires_grad=True)  # axis-angle correction of R
    t = torch.as_tensor(t0, **f64).requires_grad_(True)
    R0 = torch.as_tensor(track.R, **f64)
    j2d = torch.as_tensor(track.joints2d, **f64)
    w = torch.as_tensor(track.conf * track.valid[:, None], **f64)
    if depth is not None:
        d_obs = torch.as_tensor(depth, **f64) + flesh
        w_d = torch.as_tensor((depth > 0) & track.valid[:, None], **f64) * w
    from demobot.hands.mano import axis_angle_to_matrix

    opt = torch.optim.Adam([theta, beta, rot, t], lr=lr)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, iters)

    def orientation():
        return axis_angle_to_matrix(rot) @ R0

    def joints_cam(R):
        return layer(theta, beta.expand(T, -1), R, t)

    for _ in range(iters):
        opt.zero_grad()
        R = orientation()
        X = joints_cam(R)
        uv = X @ K_t.T
        uv = uv[..., :2] / uv[..., 2:3].clamp(min=1e-3)
        r2 = ((uv - j2d) ** 2).sum(-1)
        loss = (w * _gmof(r2, robust_px)).sum() / w.sum().clamp(min=1)
        if depth is not None:
            loss = loss + w_depth * (w_d * _gmof((X[..., 2] - d_obs) ** 2, robust_m)).sum() / w_d.sum().clamp(min=1)
        loss = loss + w_prior * ((theta - theta_hat) ** 2).sum(-1).mean()
        for x in (theta, t * 10) if smooth_orientation else (theta, rot, t * 10):  # t in dm: all terms weigh alike
            loss = loss + w_smooth * ((x[1:] - x[:-1]) ** 2).sum(-1).mean()
        if smooth_orientation:
            # the orientation itself, not its correction: R0 carries the estimator's per-frame noise, which a
            # smooth correction keeps (docs/results/sync_drift_session31/: 1.5 rad/s of wrist jitter where the
            # person's hand does not turn). Half the squared chordal distance is the squared angle for small steps.
            loss = loss + w_smooth_rot * 0.5 * ((R[1:] - R[:-1]) ** 2).sum((-2, -1)).mean()
            # second differences: noise costs, a steady motion does not (first differences alone, weighted as
            # strongly, lag a fast hand: sync_drift_session31)
            for x in (theta, t * 10, R.flatten(1)):
                loss = loss + w_accel * ((x[2:] - 2 * x[1:-1] + x[:-2]) ** 2).sum(-1).mean()
        loss.backward()
        opt.step()
        sched.step()
    with torch.no_grad():
        R = orientation()
        X = joints_cam(R)
        uv = X @ K_t.T
        uv = uv[..., :2] / uv[..., 2:3]
        err = torch.linalg.norm(uv - j2d, dim=-1)[torch.as_tensor(track.valid)]
        R_cam = R.numpy()
        Rw, tw = T_world_cam[:3, :3], T_world_cam[:3, 3]
        joints_world = X.numpy() @ Rw.T + tw
        out = HandTrack(side=track.side, theta=theta.detach().numpy(), beta=np.repeat(beta.detach().numpy()[None], T, 0),
                        R=Rw @ R_cam, t=t.detach().numpy() @ Rw.T + tw, K_hat=np.repeat(K[None], T, 0),
                        joints2d=track.joints2d, valid=track.valid, conf=track.conf, frame="world",
                        info={**track.info, "aligned": True})
    return AlignmentResult(track=out, joints3d=joints_world, interpolated=filled,
                           reprojection_px=float(err.median()) if err.numel() else float("nan"), iterations=iters)


def align_hands(tracks: dict, layers: dict, K: np.ndarray, T_world_cam: np.ndarray, depths: dict | None = None,
                **cfg) -> dict:
    """:func:`align_hand` of every hand (``tracks``, ``layers``, ``depths``: side -> ...), each in its own
    thread: the hands are independent, and torch releases the GIL in its kernels. Each thread runs its
    kernels on one core (torch's intra-op threads would contend with the other hand's, and on a loaded
    machine their barriers stall every small kernel)."""
    depths = depths or {}

    def one(side):
        torch.set_num_threads(1)  # this worker thread only (OpenMP's thread count is per calling thread)
        return align_hand(tracks[side], layers[side], K, T_world_cam, depth=depths.get(side), **cfg)

    sides = list(tracks)
    if len(sides) == 1:
        return {sides[0]: align_hand(tracks[sides[0]], layers[sides[0]], K, T_world_cam, depth=depths.get(sides[0]), **cfg)}
    with ThreadPoolExecutor(len(sides)) as pool:
        return dict(zip(sides, pool.map(one, sides)))
