"""``object_estimator=icp``: track each known mesh in the depth images by ICP (offline, no model weights).

Per frame, the depth image is back-projected to the world; points on or below the table top and
skin-coloured pixels and points near the aligned hand skeleton (the hands) are dropped; each remaining point is given to the object whose
mesh (at its previous pose) is nearest, if within ``assign_radius``. Each object's points are then
registered to points sampled on its mesh with trimesh's ICP, starting from the previous pose; the
first frame starts from the task's initial layout (the task file's object positions). A frame whose
fitness (share of points within ``inlier`` of the mesh) falls below ``min_fitness``, or with fewer
than ``min_points`` points, is lost: the previous pose is held, the frame is marked invalid and
the next frame tries again from there (recovery). Poses are returned in the camera frame.

With ``masks.dir`` set (SAM-Track id masks, :mod:`demobot.objects.masks`), an object's points in a frame
that has a mask file are the pixels of its mask (optionally eroded by ``mask_erode`` pixels against
depth edges; the object's edges constrain ICP, so 0 by default; above the
table, within ``mask_radius`` of its predicted mesh) instead of the colour/depth/hand segmentation; an
empty mask means the object is not visible (lost). Frames without a mask file fall back to the
segmentation above. ``self.report`` counts, per object, the frames of each kind.
"""
from __future__ import annotations

import logging
from collections import deque
from concurrent.futures import ThreadPoolExecutor

import cv2
import numpy as np
import trimesh
from scipy.spatial import cKDTree
from tqdm import tqdm

from demobot.hands.keypoints import BONES, palm_frame
from demobot.objects.masks import load_demo_masks, masks_config
from demobot.objects.registry import OBJECT_ESTIMATOR
from demobot.objects.track import ObjectTrack

log = logging.getLogger(__name__)


def backproject(depth: np.ndarray, K: np.ndarray, stride: int = 2,
                window: tuple[int, int, int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Camera-frame points [N,3] of valid pixels on a grid of ``stride``, and their (v, u) indices.
    ``window`` (v0, v1, u0, u1): only the grid's pixels with v0 <= v < v1, u0 <= u < u1 (same order)."""
    v0, v1, u0, u1 = window if window is not None else (0, depth.shape[0], 0, depth.shape[1])
    v0, u0 = -(-v0 // stride) * stride, -(-u0 // stride) * stride  # first grid row/column inside
    v, u = np.mgrid[v0:v1:stride, u0:u1:stride]
    z = depth[v, u]
    ok = z > 0
    u, v, z = u[ok], v[ok], z[ok]
    x = (u - K[0, 2]) * z / K[0, 0]
    y = (v - K[1, 2]) * z / K[1, 1]
    return np.stack([x, y, z], 1), np.stack([v, u], 1)


def sphere_window(spheres, K: np.ndarray, T_cw: np.ndarray, width: int, height: int) -> tuple[int, int, int, int]:
    """(v0, v1, u0, u1): a pixel window holding the image of every sphere (world centre, radius); the
    whole image if one reaches behind the camera. Conservative: the bounds of x/z and y/z over each
    sphere's bounding box."""
    v0, v1, u0, u1 = height, 0, width, 0
    for c, r in spheres:
        x, y, z = T_cw[:3, :3] @ c + T_cw[:3, 3]
        if z - r <= 1e-3:
            return 0, height, 0, width
        us = [K[0, 0] * a / b + K[0, 2] for a in (x - r, x + r) for b in (z - r, z + r)]
        vs = [K[1, 1] * a / b + K[1, 2] for a in (y - r, y + r) for b in (z - r, z + r)]
        u0, u1 = min(u0, int(np.floor(min(us)))), max(u1, int(np.ceil(max(us))) + 1)
        v0, v1 = min(v0, int(np.floor(min(vs)))), max(v1, int(np.ceil(max(vs))) + 1)
    return max(v0, 0), min(v1, height), max(u0, 0), min(u1, width)


def skin_mask(rgb: np.ndarray) -> np.ndarray:
    """A broad HSV skin-tone rule (the hands' pixels), [H,W] bool."""
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
    h, s, v = hsv[..., 0], hsv[..., 1], hsv[..., 2]
    return (h <= 30) & (s >= 25) & (s <= 190) & (v >= 90)


def _densify(kp: np.ndarray, per_bone: int = 4) -> np.ndarray:
    """Points along every bone of hands [H,21,3], so that a radius around them covers the fingers."""
    s = np.linspace(0, 1, per_bone)[:, None, None]
    a, b = kp[:, [p for p, _ in BONES]], kp[:, [c for _, c in BONES]]
    return (a[None] + s[..., None] * (b - a)[None]).reshape(-1, 3)


def _carrier(hands: np.ndarray, centre: np.ndarray, radius: float = 0.10) -> int | None:
    """Index of the hand whose fingertips surround ``centre`` (within ``radius`` of their centroid)."""
    d = [np.linalg.norm(h[[4, 8, 12, 16, 20]].mean(0) - centre) for h in hands]
    k = int(np.argmin(d))
    return k if d[k] < radius else None


def _prefetch(demo, with_rgb: bool, ahead: int = 3):
    """(depth, rgb or None) of every frame in order, decoded ``ahead`` frames ahead in a background thread
    (OpenCV's decoding releases the GIL: it overlaps the ICP of the frames before)."""
    def read(i):
        return demo.depth(i), demo.rgb(i) if with_rgb else None

    with ThreadPoolExecutor(1) as pool:
        pending = deque(pool.submit(read, i) for i in range(min(ahead, demo.num_frames)))
        for i in range(demo.num_frames):
            if i + ahead < demo.num_frames:
                pending.append(pool.submit(read, i + ahead))
            yield pending.popleft().result()


@OBJECT_ESTIMATOR.register("icp")
class DepthICP:
    def __init__(self, stride: int = 2, mesh_points: int = 1500, inlier: float = 0.006, iters: int = 30,
                 min_fitness: float = 0.6, min_points: int = 12, assign_radius: float = 0.03, table_margin: float = 0.004,
                 max_points: int = 1500, hand_radius: float = 0.02, masks: dict | None = None,
                 mask_radius: float = 0.05, mask_erode: int = 0, seed: int = 0):
        self.stride, self.mesh_points, self.inlier, self.iters = stride, mesh_points, inlier, iters
        self.min_fitness, self.min_points, self.assign_radius = min_fitness, min_points, assign_radius
        self.table_margin, self.max_points, self.seed = table_margin, max_points, seed
        self.hand_radius, self.mask_radius, self.mask_erode = hand_radius, mask_radius, mask_erode
        masks_config(masks)  # a malformed masks block fails at build time
        self.masks = masks
        self.report: dict = {}

    _grid = [np.array([dx, dy, 0.0]) for dx in (-0.015, 0.0, 0.015) for dy in (-0.015, 0.0, 0.015)]

    def _register(self, pts, samples, tree, M):
        """Rigid ICP of world points onto the mesh samples from M (object <- world); trimmed second pass."""
        for keep_within in (None, 2 * self.inlier):
            if keep_within is not None:
                d_in = tree.query(pts @ M[:3, :3].T + M[:3, 3])[0]
                if (d_in < keep_within).sum() >= self.min_points:
                    pts = pts[d_in < keep_within]
            # rigid only: trimesh's procrustes allows scale and reflection unless told not to
            M, _, _ = trimesh.registration.icp(pts, samples, initial=M, threshold=1e-6, max_iterations=self.iters,
                                               scale=False, reflection=False)
        d = tree.query(pts @ M[:3, :3].T + M[:3, 3])[0]
        return M, float(np.mean(d < self.inlier)), float(d.mean())

    def estimate(self, demo, context: dict | None = None) -> dict[str, ObjectTrack]:
        """``context``: ``init_poses`` object -> [4,4] world pose in the first frame (the task's layout),
        ``table_top`` (m), ``hand_joints`` [T,H,21,3] world keypoints of the aligned hands."""
        context = context or {}
        init_poses, table_top = context.get("init_poses"), context.get("table_top")
        hand_joints = context.get("hand_joints")
        if not init_poses:
            raise ValueError("object_estimator=icp needs the objects' initial poses (the task's layout)")
        rng = np.random.default_rng(self.seed)
        K, T_wc = demo.camera.K, demo.camera.T_world_cam
        T_cw = np.linalg.inv(T_wc)
        names = list(demo.objects)
        samples = {n: np.asarray(trimesh.sample.sample_surface(demo.mesh(n), self.mesh_points, seed=self.seed)[0])
                   for n in names}
        trees = {n: cKDTree(samples[n]) for n in names}
        pose = {n: np.asarray(init_poses[n], float) for n in names}
        prev = dict(pose)
        valid_prev = {n: False for n in names}
        out = {n: np.zeros((demo.num_frames, 4, 4)) for n in names}
        valid = {n: np.zeros(demo.num_frames, bool) for n in names}
        fitness = {n: np.zeros(demo.num_frames) for n in names}
        top = table_top if table_top is not None else min(p[2, 3] for p in pose.values())
        masks = load_demo_masks(demo, self.masks)
        counts = {n: {"mask_frames": 0, "own_segmentation_frames": 0} for n in names}
        kernel = np.ones((2 * self.mask_erode + 1,) * 2, np.uint8)
        # a point farther than this from an object's centre is farther than assign_radius / mask_radius
        # from every point of its mesh: each frame's points are cropped to these spheres first
        centroid = {n: samples[n].mean(0) for n in names}
        reach = {n: float(np.linalg.norm(samples[n] - centroid[n], axis=1).max())
                 + max(self.assign_radius, self.mask_radius) for n in names}
        frames = _prefetch(demo, with_rgb=masks is None)
        for i in tqdm(range(demo.num_frames), desc="object ICP", unit="frame", disable=demo.num_frames < 30):
            depth, rgb = next(frames)
            # predict: an object near a hand moves with that hand (this is also how a lost object that is
            # being carried is found again); otherwise constant velocity
            guess = {}
            for n in names:
                centre = pose[n][:3, :3] @ samples[n].mean(0) + pose[n][:3, 3]
                carried = None if hand_joints is None or i == 0 else _carrier(hand_joints[i - 1], centre)
                if carried is not None:
                    H0, H1 = palm_frame(hand_joints[i - 1][carried]), palm_frame(hand_joints[i][carried])
                    guess[n] = H1 @ np.linalg.inv(H0) @ pose[n]
                else:
                    guess[n] = pose[n] @ (np.linalg.inv(prev[n]) @ pose[n]) if valid_prev[n] else pose[n]
            spheres = [(guess[n][:3, :3] @ centroid[n] + guess[n][:3, 3], reach[n]) for n in names]
            pc, vu = backproject(depth, K, self.stride, sphere_window(spheres, K, T_cw, *depth.shape[::-1]))
            pw_all = pc @ T_wc[:3, :3].T + T_wc[:3, 3]
            keep = pw_all[:, 2] > top + self.table_margin
            near_any = np.zeros(len(pw_all), bool)
            for c, r in spheres:
                d = pw_all - c
                near_any |= np.einsum("ij,ij->i", d, d) < r ** 2
            keep &= near_any
            pw_all, vu = pw_all[keep], vu[keep]
            above = np.ones(len(pw_all), bool)  # (the crop kept only points above the table)
            frame_masks = {n: masks.get(n, i) for n in names} if masks is not None else {}
            frame_masks = {n: m for n, m in frame_masks.items() if m is not None}
            own = [n for n in names if n not in frame_masks]
            claimed = np.zeros(len(pw_all), bool)
            for m in frame_masks.values():
                claimed |= m[vu[:, 0], vu[:, 1]]
            points = {}
            for n, m in frame_masks.items():  # the imported mask is the object's segmentation
                inner = cv2.erode(m.astype(np.uint8), kernel).astype(bool) if self.mask_erode > 0 else m
                pts = pw_all[inner[vu[:, 0], vu[:, 1]] & above]
                if len(pts):
                    pts = pts[trees[n].query((pts - guess[n][:3, 3]) @ guess[n][:3, :3])[0] < self.mask_radius]
                points[n] = pts
                counts[n]["mask_frames"] += 1
            if own:  # the others: colour/depth background segmentation, minus the other objects' masks
                skin = skin_mask(rgb if rgb is not None else demo.rgb(i))[vu[:, 0], vu[:, 1]]
                pw = pw_all[above & ~skin & ~claimed]
                # each point on its own: the nearest object's mesh within assign_radius (bounded queries:
                # the far background costs nothing; a distance beyond the bound reads inf), then, of
                # those points, the ones farther than hand_radius from the hand skeleton (the same
                # points as filtering the hands out first, at a fraction of the queries)
                dist = np.stack([trees[n].query((pw - guess[n][:3, 3]) @ guess[n][:3, :3],
                                                distance_upper_bound=self.assign_radius)[0] for n in own], 1)
                owner = np.argmin(dist, 1)
                near = dist[np.arange(len(pw)), owner] < self.assign_radius
                pw, owner = pw[near], owner[near]
                if hand_joints is not None and len(pw):
                    bones = _densify(hand_joints[i].reshape(-1, 21, 3))
                    off_hand = cKDTree(bones).query(pw, distance_upper_bound=self.hand_radius)[0] > self.hand_radius
                    pw, owner = pw[off_hand], owner[off_hand]
                for k, n in enumerate(own):
                    points[n] = pw[owner == k]
                    counts[n]["own_segmentation_frames"] += 1
            for n in names:
                pts = points[n]
                if len(pts) > self.max_points:
                    pts = pts[rng.choice(len(pts), self.max_points, replace=False)]
                ok = False
                if len(pts) >= self.min_points:
                    # the first frame, and a frame after a loss, start from a small grid of positions
                    # around the guess: a thin object is easily locked off by a centimetre
                    offsets = [np.zeros(3)] if valid_prev[n] or (i > 0 and valid[n][i - 1]) else self._grid
                    best = None
                    for off in offsets:
                        start = guess[n].copy()
                        start[:3, 3] += off
                        M, fit, res = self._register(pts, samples[n], trees[n], np.linalg.inv(start))
                        if best is None or (fit, -res) > (best[1], -best[2]):
                            best = (M, fit, res)
                    M, fit, _ = best
                    fitness[n][i] = fit
                    if fit >= self.min_fitness:
                        prev[n], pose[n], ok = pose[n], np.linalg.inv(M), True
                if not ok:  # lost: hold the prediction, the next frame searches from there
                    prev[n], pose[n] = pose[n], guess[n]
                valid[n][i] = ok
                valid_prev[n] = ok and i > 0 and valid[n][i - 1]
                out[n][i] = T_cw @ pose[n]
        self.report = {n: {**counts[n], "frames_lost": int((~valid[n]).sum())} for n in names}
        if masks is not None:
            self.report["missing_mask_frames"] = masks.missing_frames
            log.info("object ICP: SAM-Track masks used in %s frames, own segmentation in %s (%d frames without a mask file)",
                     {n: c["mask_frames"] for n, c in counts.items()},
                     {n: c["own_segmentation_frames"] for n, c in counts.items()}, masks.missing_frames)
        return {n: ObjectTrack(poses=out[n], valid=valid[n], frame="camera") for n in names}
