"""Render the synthetic person's hands and the task objects with MuJoCo, offscreen (EGL or OSMesa).

The hands are skin-coloured capsules on MANO's bones and a convex palm, each a mocap body placed per
frame from the 21 keypoints; the objects are mocap bodies with their meshes. The camera is a pinhole
with square pixels and the principal point at the image centre (what MuJoCo renders), so the
demo's K is exact.
"""
from __future__ import annotations

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

from demobot.hands import skeleton
from demobot.utils.rotations import pose_matrix

SKIN = [0.86, 0.66, 0.54, 1.0]
OBJECT_COLOURS = [[0.15, 0.35, 0.85, 1], [0.92, 0.45, 0.10, 1], [0.20, 0.70, 0.30, 1], [0.75, 0.2, 0.6, 1]]
# bones as pairs of OpenPose keypoints, with capsule radii (m)
BONES = [((1, 2), 0.0115), ((2, 3), 0.0105), ((3, 4), 0.0095)]
for _base, _scale in ((5, 1.0), (9, 1.03), (13, 0.97), (17, 0.86)):
    BONES += [((_base, _base + 1), 0.0098 * _scale), ((_base + 1, _base + 2), 0.0088 * _scale),
              ((_base + 2, _base + 3), 0.0080 * _scale)]


def look_at(pos, target, up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """T_world_cam (OpenCV axes: x right, y down, z forward) of a camera at ``pos`` looking at ``target``."""
    z = np.asarray(target, float) - np.asarray(pos, float)
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return pose_matrix(np.stack([x, y, z], 1), pos)


def _quat(R) -> list[float]:
    x, y, z, w = Rotation.from_matrix(R).as_quat()
    return [w, x, y, z]


def _palm_mesh(side: str) -> trimesh.Trimesh:
    J, _ = skeleton.rest_skeleton(side=side)
    s = 1 if side == "right" else -1
    pts = np.array([[0, 0.028 * s, 0], [0, -0.030 * s, 0], J[1], J[4], J[10], J[7], J[13]])
    pts[2:, 0] -= 0.004  # the palm ends just before the knuckles
    return trimesh.convex.convex_hull(np.concatenate([pts + [0, 0, 0.011], pts - [0, 0, 0.013]]))


def build_render_model(task, assets: dict, sides, camera: dict, table_height: float):
    import mujoco

    spec = mujoco.MjSpec()
    spec.visual.global_.offwidth, spec.visual.global_.offheight = int(camera["width"]), int(camera["height"])
    spec.visual.quality.shadowsize = 2048
    w = spec.worldbody
    w.add_light(pos=[0.6, 0.4, 2.4], dir=[-0.3, -0.2, -1], diffuse=[0.7, 0.7, 0.7], castshadow=True)
    w.add_light(pos=[0.8, -0.6, 1.8], dir=[-0.4, 0.3, -1], diffuse=[0.35, 0.35, 0.35], castshadow=False)
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    w.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[4, 4, 0.1], rgba=[0.55, 0.55, 0.58, 1])
    w.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, pos=[0, 0, table_height / 2], size=[0.6, 0.8, table_height / 2],
               rgba=[0.72, 0.62, 0.50, 1])
    w.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, pos=[-1.6, 0, 1.0], size=[0.05, 3, 1.0], rgba=[0.85, 0.85, 0.82, 1])
    T = np.asarray(camera["T_world_cam"])
    R_mj = T[:3, :3] @ np.diag([1.0, -1.0, -1.0])  # MuJoCo cameras look along -z with y up
    fovy = float(np.degrees(2 * np.arctan(camera["height"] / 2 / camera["fy"])))
    w.add_camera(name="demo", pos=T[:3, 3].tolist(), quat=_quat(R_mj), fovy=fovy)
    for k, (name, asset) in enumerate(assets.items()):
        mesh = spec.add_mesh(name=f"{name}_mesh")
        v = asset.visual
        mesh.uservert = np.asarray(v.vertices, np.float32).ravel().tolist()
        mesh.userface = np.asarray(v.faces, np.int32).ravel().tolist()
        b = w.add_body(name=f"obj/{name}", mocap=True)
        b.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mesh.name, rgba=OBJECT_COLOURS[k % len(OBJECT_COLOURS)],
                   contype=0, conaffinity=0)
    J_rest = {}
    for side in sides:
        palm = _palm_mesh(side)
        mesh = spec.add_mesh(name=f"{side}_palm")
        mesh.uservert = np.asarray(palm.vertices, np.float32).ravel().tolist()
        mesh.userface = np.asarray(palm.faces, np.int32).ravel().tolist()
        b = w.add_body(name=f"{side}/palm", mocap=True)
        b.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mesh.name, rgba=SKIN, contype=0, conaffinity=0)
        J, tips = skeleton.rest_skeleton(side=side)
        kp = np.concatenate([J, tips])[skeleton.OPENPOSE_FROM_MANO]
        J_rest[side] = kp
        for i, ((a, c), r) in enumerate(BONES):
            half = np.linalg.norm(kp[c] - kp[a]) / 2
            bb = w.add_body(name=f"{side}/bone{i}", mocap=True)
            bb.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[r, half, 0], rgba=SKIN, contype=0, conaffinity=0)
    spec.option.gravity = [0, 0, 0]
    return spec.compile()


class DemoRenderer:
    def __init__(self, model, camera: dict):
        import mujoco

        self.mujoco, self.model = mujoco, model
        self.data = mujoco.MjData(model)
        self.renderer = mujoco.Renderer(model, int(camera["height"]), int(camera["width"]))
        self._mocap = {model.body(b).name: model.body_mocapid[b] for b in range(model.nbody) if model.body_mocapid[b] >= 0}

    def _set(self, name, pos, R):
        i = self._mocap[name]
        self.data.mocap_pos[i] = pos
        self.data.mocap_quat[i] = _quat(R)

    def pose(self, objects: dict, hands: dict) -> None:
        """objects: name -> [4,4]; hands: side -> (R [3,3], t [3], keypoints [21,3] world)."""
        for name, T in objects.items():
            self._set(f"obj/{name}", T[:3, 3], T[:3, :3])
        for side, (R, t, kp) in hands.items():
            self._set(f"{side}/palm", t, R)
            for i, ((a, c), _) in enumerate(BONES):
                d = kp[c] - kp[a]
                z = d / np.linalg.norm(d)
                x = np.cross(z, [0.0, 0.0, 1.0] if abs(z[2]) < 0.9 else [1.0, 0.0, 0.0])
                x /= np.linalg.norm(x)
                self._set(f"{side}/bone{i}", (kp[a] + kp[c]) / 2, np.stack([x, np.cross(z, x), z], 1))
        self.mujoco.mj_forward(self.model, self.data)

    def render(self) -> tuple[np.ndarray, np.ndarray]:
        r = self.renderer
        r.update_scene(self.data, camera="demo")
        rgb = r.render().copy()
        r.enable_depth_rendering()
        r.update_scene(self.data, camera="demo")
        depth = r.render().copy()
        r.disable_depth_rendering()
        return rgb, depth

    def close(self):
        self.renderer.close()
