"""``arm_ik=dls``: damped least-squares IK with pinocchio, the hand's palm frame as end effector.

Each frame starts from the previous solution (the first from ``q_init`` or the home posture), and
from home and a few seeded random postures if that does not converge. A step
is the damped pseudo-inverse solution of the 6D pose error log6(T_palm^-1 T_target), plus a pull
towards the home posture projected into the Jacobian's null space (so it never biases the pose),
then clipped to the joint limits. Frames that do not converge are reported, not hidden.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from demobot.retarget.registry import ARM_IK


@dataclass
class IKRobot:
    arm: str
    hand: str
    T_world_base: np.ndarray  # [4,4] pose of the arm's base link in the world
    name: str | None = None  # the robot's name in the scene (scene.info.robot), for scene-aware solvers


@dataclass
class ArmMotion:
    q: np.ndarray  # [T, na]
    pos_err: np.ndarray  # [T] m
    rot_err: np.ndarray  # [T] rad
    reachable: np.ndarray  # [T] bool: converged within the tolerances
    # [T] bool: the pose alone is reachable, but the solver gave it up to keep the arms clear of the
    # table and of each other, or to keep within its per-frame joint step (None: a solver without either)
    tradeoff: np.ndarray | None = None


def arm_model(robot: IKRobot):
    """(pinocchio, arm model with the hand joints locked, palm frame id, home posture): the hand's joints
    do not move its palm, so the arm chain alone is the IK's model."""
    import pinocchio as pin

    from demobot.robots.urdf import compose_chain, home_posture

    urdf, names = compose_chain(robot.arm, robot.hand)
    full = pin.buildModelFromXML(urdf)
    lock = [full.getJointId(j) for j in names.hand_joints]
    model = pin.buildReducedModel(full, lock, pin.neutral(full))
    home = np.array(home_posture(robot.arm, robot.hand)[:len(names.arm_joints)])
    q_home = np.zeros(model.nq)
    for k, j in enumerate(names.arm_joints):
        q_home[model.idx_qs[model.getJointId(j)]] = home[k]
    return pin, model, model.getFrameId(names.palm), q_home


@ARM_IK.register("dls")
class DampedLeastSquaresIK:
    def __init__(self, damping=1e-3, posture_weight=0.1, max_iters=100, tol_pos=1e-4, tol_rot=1e-3,
                 max_step: float = 0.2, restarts: int = 4):
        self.damping, self.posture_weight = damping, posture_weight
        self.max_iters, self.tol_pos, self.tol_rot = max_iters, tol_pos, tol_rot
        self.max_step, self.restarts = max_step, restarts

    def _model(self, robot: IKRobot):
        return arm_model(robot)

    def _solve_one(self, pin, model, data, fid, target, q, q_home):
        lo, hi = model.lowerPositionLimit, model.upperPositionLimit
        eye6, eye = np.eye(6), np.eye(model.nv)
        for _ in range(self.max_iters):
            pin.framesForwardKinematics(model, data, q)
            iMd = data.oMf[fid].actInv(target)
            err = pin.log(iMd).vector
            if np.linalg.norm(err[:3]) < self.tol_pos and np.linalg.norm(err[3:]) < self.tol_rot:
                break
            J = pin.computeFrameJacobian(model, data, q, fid)  # LOCAL frame
            J = -pin.Jlog6(iMd.inverse()) @ J
            J_pinv = J.T @ np.linalg.inv(J @ J.T + self.damping * eye6)
            v = -J_pinv @ err + (eye - J_pinv @ J) @ (self.posture_weight * (q_home - q))
            n = np.linalg.norm(v)
            if n > self.max_step:  # long steps against the joint limits stall the solve
                v *= self.max_step / n
            q = np.clip(pin.integrate(model, q, v), lo, hi)
        pin.framesForwardKinematics(model, data, q)
        err = pin.log(data.oMf[fid].actInv(target)).vector
        return q, float(np.linalg.norm(err[:3])), float(np.linalg.norm(err[3:]))

    def solve(self, robot: IKRobot, base_poses, q_init=None) -> ArmMotion:
        pin, model, fid, q_home = self._model(robot)
        data = model.createData()
        T_base_world = np.linalg.inv(np.asarray(robot.T_world_base))
        lo, hi = model.lowerPositionLimit, model.upperPositionLimit
        q = np.clip(q_home if q_init is None else np.asarray(q_init, dtype=float), lo, hi)
        rng = np.random.default_rng(0)
        out_q, pos_err, rot_err = [], [], []
        for T_target in np.asarray(base_poses):
            target = pin.SE3(T_base_world @ T_target)
            # warm start from the previous frame; if that does not converge, from home and from a few
            # seeded random postures (a local solver can stall against the joint limits)
            best = self._solve_one(pin, model, data, fid, target, q, q_home)
            starts = [q_home] + [rng.uniform(lo, hi) for _ in range(self.restarts)]
            for q0 in starts:
                if best[1] < self.tol_pos and best[2] < self.tol_rot:
                    break
                cand = self._solve_one(pin, model, data, fid, target, q0, q_home)
                if cand[1] + 0.1 * cand[2] < best[1] + 0.1 * best[2]:
                    best = cand
            q = best[0]
            out_q.append(q.copy())
            pos_err.append(best[1])
            rot_err.append(best[2])
        pos_err, rot_err = np.array(pos_err), np.array(rot_err)
        return ArmMotion(q=np.array(out_q), pos_err=pos_err, rot_err=rot_err,
                         reachable=(pos_err <= self.tol_pos) & (rot_err <= self.tol_rot))
