"""Stage ``demo``: write the task's synthetic demonstration folder, with ground truth.

The frames are rendered one at a time and streamed to disk (write_demo is atomic, so an interrupted
run leaves no demo folder that looks complete). Deterministic: the motion has no random draws, and
rendering is deterministic for a given Mesa/driver.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from demobot.demo.format import Camera, write_demo
from demobot.demo.synthetic.motion import DemoScript, build_motion
from demobot.demo.synthetic.render import DemoRenderer, build_render_model, look_at
from demobot.hands.mano import OpenSkeleton
from demobot.objects import make_object


def hand_keypoints(layer, R, t, theta) -> np.ndarray:
    f64 = dict(dtype=torch.float64)
    T = len(t)
    with torch.no_grad():
        kp = layer(torch.as_tensor(theta, **f64), torch.zeros(T, 10, **f64), torch.as_tensor(R, **f64),
                   torch.as_tensor(t, **f64))
    return kp.numpy()


def project(K, T_world_cam, pts) -> tuple[np.ndarray, np.ndarray]:
    """Pixel coordinates [...,2] and camera depth [...] of world points [...,3]."""
    T_cw = np.linalg.inv(T_world_cam)
    pc = pts @ T_cw[:3, :3].T + T_cw[:3, 3]
    uv = pc @ np.asarray(K).T
    return uv[..., :2] / uv[..., 2:3], pc[..., 2]


def generate_demo(task, out_dir, demo_cfg: dict, max_frames: int | None = None, progress: bool = True,
                  extra: dict | None = None) -> Path:
    cfg = dict(demo_cfg)
    cam_cfg = cfg.pop("camera")
    script = DemoScript(**cfg)
    assets = {o.name: make_object(o.name, o.shape, **o.params) for o in task.objects}
    sides = sorted({r.hand.replace("allegro_", "") for r in task.robots})
    layers = {s: OpenSkeleton(s) for s in sides}
    motion = build_motion(task, assets, script, layers)
    T = motion["num_frames"] if max_frames is None else min(max_frames, motion["num_frames"])

    W, H, f = int(cam_cfg["width"]), int(cam_cfg["height"]), float(cam_cfg["fy"])
    K = np.array([[f, 0, W / 2], [0, f, H / 2], [0, 0, 1.0]])
    T_wc = look_at(cam_cfg["pos"], cam_cfg["look_at"])
    camera = Camera(K=K, width=W, height=H, depth_scale=0.001, T_world_cam=T_wc)
    model = build_render_model(task, assets, sides, {"width": W, "height": H, "fy": f, "T_world_cam": T_wc},
                               task.table_height)
    kps = {s: hand_keypoints(layers[s], m["R"][:T], m["t"][:T], m["theta"][:T]) for s, m in motion["hands"].items()}
    gt = {"K": K, "T_world_cam": T_wc, "hand_layer": np.array("open_skeleton"), "fps": np.array(script.fps)}
    for s, m in motion["hands"].items():
        uv, z = project(K, T_wc, kps[s])
        gt.update({f"{s}_theta": m["theta"][:T], f"{s}_beta": np.zeros(10), f"{s}_R": m["R"][:T], f"{s}_t": m["t"][:T],
                   f"{s}_joints3d": kps[s], f"{s}_joints2d": uv, f"{s}_depth": z, f"{s}_closure": m["closure"][:T]})
    for n, poses in motion["objects"].items():
        gt[f"object_{n}"] = poses[:T]
    visible = {s: np.zeros((T, 21), bool) for s in sides}
    renderer = DemoRenderer(model, {"width": W, "height": H})

    def frames():
        for i in tqdm(range(T), desc=f"render demo ({task.task_name})", unit="frame", disable=not progress):
            renderer.pose({n: p[i] for n, p in motion["objects"].items()},
                          {s: (m["R"][i], m["t"][i], kps[s][i]) for s, m in motion["hands"].items()})
            rgb, depth = renderer.render()
            for s in sides:  # visible: nothing but its own flesh (up to 3 cm, palm seen edge-on) in front of it
                uv = np.round(gt[f"{s}_joints2d"][i]).astype(int)
                inside = (uv[:, 0] >= 0) & (uv[:, 0] < W) & (uv[:, 1] >= 0) & (uv[:, 1] < H)
                d = np.where(inside, depth[uv[:, 1].clip(0, H - 1), uv[:, 0].clip(0, W - 1)], 0)
                visible[s][i] = inside & (d > gt[f"{s}_depth"][i] - 0.03)
            yield rgb, depth

    current = {}

    def rgb_frames():
        for rgb, depth in frames():
            current["depth"] = depth
            yield rgb

    def depth_frames():
        while True:
            yield current.pop("depth")

    def truth():
        renderer.close()
        return {**gt, **{f"{s}_visible": visible[s] for s in sides}}

    keyframes = [k for k in motion["keyframes"] if k.frame < T]
    # write_demo zips the two streams, so each depth frame is taken right after its colour frame
    return write_demo(out_dir, task=task.task_name, fps=script.fps, camera=camera, keyframes=keyframes,
                      objects={n: a.visual for n, a in assets.items()}, rgb_frames=rgb_frames(),
                      depth_frames=depth_frames(), source="synthetic", ground_truth=truth,
                      extra={"hand_layer": "open_skeleton", **(extra or {})})
