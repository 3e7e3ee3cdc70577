"""Signed distances between the robots' colliders and the table or the other robot, from MuJoCo itself.

The arm IK and the pipeline's report both use this: it runs MuJoCo's own collision on a private copy of
the scene's model (the very primitives the simulator uses), with a margin on the robots' geoms so that
pairs closer than ``activation`` are reported before they touch. Objects are left out: the hands are
meant to touch them, and during IK they are not at their demonstrated poses anyway.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass
class Contacts:
    """Near pairs of one configuration; ``A @ dq`` is the first-order change of ``dist``."""

    dist: np.ndarray  # [k] m, negative = penetration
    A: np.ndarray  # [k, n] d dist / d q_arms (the solver's stacked arm joints)
    robots: np.ndarray  # [k, 2] robot index of each geom, -1 for the table (or any static geom)
    geoms: np.ndarray  # [k, 2] the MuJoCo geom ids of each pair

    @classmethod
    def empty(cls, n: int) -> Contacts:
        return cls(np.zeros(0), np.zeros((0, n)), np.zeros((0, 2), int), np.zeros((0, 2), int))


class SceneCollider:
    """Collision queries on the scene with the robots' joints set from a full actuator-order vector.

    ``robot_names`` fixes the order of the stacked arm-joint vector the Jacobians are taken in.
    """

    def __init__(self, scene, robot_names, activation: float = 0.05):
        info = scene.info
        self.m = m = copy.deepcopy(scene.model)  # margins and disabled objects must not leak into the scene
        self.d = mujoco.MjData(m)
        self.info, self.activation = info, float(activation)
        self.robots = [info.robot(n) for n in robot_names]
        root_to_robot = {int(r.base_body): i for i, r in enumerate(self.robots)}
        objects = {int(o.body) for o in info.objects}
        self.geom_robot = np.full(m.ngeom, -1)
        for g in range(m.ngeom):
            root = int(m.body_rootid[m.geom_bodyid[g]])
            if root in objects:
                m.geom_contype[g] = m.geom_conaffinity[g] = 0
            self.geom_robot[g] = root_to_robot.get(root, -1)
        m.geom_margin[:] = self.activation
        # the stacked arm joints: robot 0's arm dofs, then robot 1's, ...
        self.dofs = np.concatenate([r.dof_adr[:r.n_arm] for r in self.robots]).astype(int)
        self.qadr = [r.qpos_adr[:r.n_arm].astype(int) for r in self.robots]
        self._jp1, self._jp2 = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        self.set_posture(None)

    def set_posture(self, q_actuators) -> None:
        """Every joint but the arms' (the hands' retargeted angles of this frame), in actuator order."""
        self.d.qpos[:] = self.info.posture_qpos(q_actuators)

    def query(self, q_arms, jacobian: bool = True) -> Contacts:
        """Pairs closer than ``activation`` with the arms at ``q_arms`` (one vector per robot)."""
        m, d = self.m, self.d
        for adr, q in zip(self.qadr, q_arms):
            d.qpos[adr] = q
        mujoco.mj_kinematics(m, d)
        if jacobian:
            mujoco.mj_comPos(m, d)
        mujoco.mj_collision(m, d)
        n = len(self.dofs)
        if d.ncon == 0:
            return Contacts.empty(n)
        con = d.contact
        g = np.stack([con.geom1[:d.ncon], con.geom2[:d.ncon]], 1)
        dist = con.dist[:d.ncon]
        # robot-robot and robot-table pairs only, each once at its nearest point: a box pair's several
        # contact points would add near-duplicate rows to the solver and nothing to the distance
        order = np.lexsort((dist, g[:, 1], g[:, 0]))
        first = np.ones(len(order), bool)
        first[1:] = (np.diff(g[order], axis=0) != 0).any(1)
        keep = order[first & (self.geom_robot[g[order]] >= 0).any(1)]
        g, dist = g[keep], dist[keep].copy()
        A = np.zeros((len(g), n))
        if jacobian:
            pos, normal = con.pos[:d.ncon][keep], con.frame[:d.ncon, :3][keep]
            for k in range(len(g)):
                A[k] = self._distance_jacobian(g[k], pos[k], normal[k], dist[k])
        return Contacts(dist, A, self.geom_robot[g], g)

    def _distance_jacobian(self, geoms, pos, normal, dist) -> np.ndarray:
        # MuJoCo's contact point lies midway between the surfaces, its normal points from geom1 to geom2:
        # the distance grows at n . (v(p2) - v(p1)) with p1, p2 the witness points on either surface
        m, d = self.m, self.d
        p1, p2 = pos - 0.5 * dist * normal, pos + 0.5 * dist * normal
        mujoco.mj_jac(m, d, self._jp1, None, p1, int(m.geom_bodyid[geoms[0]]))
        mujoco.mj_jac(m, d, self._jp2, None, p2, int(m.geom_bodyid[geoms[1]]))
        return normal @ (self._jp2 - self._jp1)[:, self.dofs]


def collision_report(scene, q: np.ndarray) -> dict:
    """Per robot: frames where its colliders penetrate the table or another robot, and the deepest (mm).

    ``q`` [T, nu] is the full-body trajectory in actuator order, as the artifact stores it.
    """
    names = [r.name for r in scene.info.robots]
    col = SceneCollider(scene, names, activation=0.0)
    frames = np.zeros((len(names), len(q)), bool)
    depth = np.zeros(len(names))
    for t, qt in enumerate(q):
        col.set_posture(qt)
        c = col.query([qt[r.actuator_ids[:r.n_arm]] for r in col.robots], jacobian=False)
        for i in range(len(names)):
            hit = (c.robots == i).any(1) & (c.dist < 0)
            if hit.any():
                frames[i, t] = True
                depth[i] = max(depth[i], -c.dist[hit].min())
    return {n: {"arm_collision_frames": int(frames[i].sum()), "max_penetration_mm": round(float(depth[i] * 1e3), 1)}
            for i, n in enumerate(names)}
