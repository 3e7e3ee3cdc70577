"""Index maps of a compiled scene: where each robot's joints, actuators and bodies live in the model."""
from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from demobot.robots.urdf import HANDS


def is_collider(model, geom: int) -> bool:
    """The geom takes part in contacts (a visual-only geom has contype = conaffinity = 0)."""
    return bool(model.geom_contype[geom] or model.geom_conaffinity[geom])


@dataclass
class RobotInfo:
    name: str
    arm: str
    hand: str
    joint_names: list[str]  # scene names, arm joints then hand joints
    n_arm: int
    qpos_adr: np.ndarray  # [nj] into qpos
    dof_adr: np.ndarray  # [nj] into qvel
    actuator_ids: np.ndarray  # [nj]
    base_body: int
    flange_body: int
    palm_body: int
    fingertip_bodies: np.ndarray  # [nf]
    home: np.ndarray  # [nj] joint angles of the home posture

    def flexion_actuators(self) -> np.ndarray:
        """Actuator ids of the hand joints that close it for a positive angle (``HandSpec.flexion``)."""
        flex = set(HANDS[self.hand].flexion)
        return np.array([int(a) for j, a in zip(self.joint_names[self.n_arm:], self.actuator_ids[self.n_arm:])
                         if j.split("/", 1)[1] in flex], dtype=int)


@dataclass
class ObjectInfo:
    name: str
    body: int
    qpos_adr: int | None  # start of the free joint's 7 numbers, None if welded
    dof_adr: int | None
    keypoint_sites: np.ndarray  # [K]
    keypoints_local: np.ndarray  # [K, 3]
    axis_symmetric: bool
    init_pos: np.ndarray  # [3]
    init_quat: np.ndarray  # [4] wxyz
    # [P, 3] object frame: points sampled on the visual surface (r_grasp's "closest surface point"), kept
    # here so a machine without trimesh (the GPU machine, reading a scene file) has them
    surface_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))


@dataclass
class SceneInfo:
    robots: list[RobotInfo]
    objects: list[ObjectInfo]
    table_top: float
    home_qpos: np.ndarray  # [nq]
    kp: np.ndarray  # [nu] default PD gains per actuator
    kd: np.ndarray
    effort: np.ndarray  # [nu] torque limit (stall torque of the motor model), Nm
    velocity: np.ndarray  # [nu] no-load joint speed, rad/s
    joint_range: np.ndarray  # [nu, 2]
    actuator_qpos_adr: np.ndarray  # [nu] the joint each actuator drives
    actuator_dof_adr: np.ndarray
    extra: dict = field(default_factory=dict)

    def actuator_joint_names(self) -> list[str]:
        """Scene joint name ("<robot>/<urdf joint>") of each actuator, in actuator order."""
        names = [None] * len(self.kp)
        for r in self.robots:
            for k, jn in enumerate(r.joint_names):
                names[int(r.actuator_ids[k])] = jn
        return names

    def robot(self, name: str) -> RobotInfo:
        for r in self.robots:
            if r.name == name:
                return r
        raise KeyError(f"no robot '{name}' in scene: {[r.name for r in self.robots]}")

    def object(self, name: str) -> ObjectInfo:
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(f"no object '{name}' in scene: {[o.name for o in self.objects]}")

    def posture_qpos(self, q_actuators=None, object_poses: dict | None = None) -> np.ndarray:
        """[nq] one kinematic frame of a trajectory: the home posture with the actuated joints at
        ``q_actuators`` (actuator order) and each free object at its pose in ``object_poses`` (name -> 4x4)."""
        qpos = self.home_qpos.copy()
        if q_actuators is not None:
            qpos[self.actuator_qpos_adr] = q_actuators
        for name, T in (object_poses or {}).items():
            o = self.object(name)
            if o.qpos_adr is not None:
                T = np.asarray(T, dtype=np.float64)
                qpos[o.qpos_adr:o.qpos_adr + 3] = T[:3, 3]
                quat = np.zeros(4)
                mujoco.mju_mat2Quat(quat, np.ascontiguousarray(T[:3, :3]).ravel())
                qpos[o.qpos_adr + 3:o.qpos_adr + 7] = quat
        return qpos
