"""``arm_ik=dls_collision``: both arms solved together per frame, clear of the table and of each other.

Same palm-pose task and tolerances as ``arm_ik=dls`` (pinocchio, log6 error); what it adds, and why:

- Frame 0 is, among many seeded solutions that reach the target, the one nearest the home posture the
  robots start from in simulation (``dls`` took the first restart that converged: a contorted branch).
- Every later frame starts from the previous one and keeps each joint within ``max_frame_step`` of it,
  so there are no branch flips. If the pose does not converge there, seeded restarts inside that box
  are tried, the one nearest the previous frame winning (continuity over the lowest error); if none
  reaches it inside the box, the arm moves one box towards the nearest solution outside it and keeps
  that as its goal for the next frames.
- Collision avoidance (``solve_scene``, which the pipeline calls with its MuJoCo scene): every iteration
  runs MuJoCo's own collision on the scene's colliders, with the hands at their retargeted angles, and
  each robot collider nearer than ``clearance`` to the table or to the other robot adds a row "this
  distance grows to the clearance" (its MuJoCo Jacobian in both arms' joints) to the damped
  Gauss-Newton system, weighted by ``collision_weight``; a line search on the weighted sum keeps the
  iterations from chattering as contacts come and go. Where the redundancy (the elbows) can clear a
  contact the pose pays nothing; where it cannot, the palm gives way, the frame is marked ``tradeoff``
  and its pose error says by how much. Such a frame is solved from the previous frame (sliding along the
  obstacle) and from the pose solution (climbing out of the overlap); the better compromise wins, a
  little in favour of the one nearer the previous frame (``continuity_weight``).
- The pull towards home acts in the exact null space of the tasks, so it leaves no pose error behind
  (``dls``'s damped projector leaks it into the task and stops at ~1 mm).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from demobot.retarget.arm_dls import ArmMotion, IKRobot, arm_model
from demobot.retarget.collision import Contacts, SceneCollider
from demobot.retarget.registry import ARM_IK


@dataclass
class _Arm:
    """One arm's palm-pose task in its base frame (pinocchio, hand joints locked)."""

    pin: object
    model: object
    data: object
    fid: int
    q_home: np.ndarray
    T_base_world: np.ndarray

    @classmethod
    def build(cls, robot: IKRobot) -> _Arm:
        pin, model, fid, q_home = arm_model(robot)
        return cls(pin, model, model.createData(), fid, q_home, np.linalg.inv(np.asarray(robot.T_world_base)))

    @property
    def limits(self) -> tuple[np.ndarray, np.ndarray]:
        return self.model.lowerPositionLimit, self.model.upperPositionLimit

    def target(self, T_world) -> object:
        return self.pin.SE3(self.T_base_world @ np.asarray(T_world))

    def task(self, q, target):
        """(6D log error in the palm frame, its Jacobian [6, na], position error m, rotation error rad)."""
        pin = self.pin
        pin.framesForwardKinematics(self.model, self.data, q)
        iMd = self.data.oMf[self.fid].actInv(target)
        err = pin.log(iMd).vector
        J = -pin.Jlog6(iMd.inverse()) @ pin.computeFrameJacobian(self.model, self.data, q, self.fid)
        return err, J, float(np.linalg.norm(iMd.translation)), float(np.linalg.norm(pin.log3(iMd.rotation)))


@dataclass
class _Result:
    qs: list  # per arm [na]
    pos_err: np.ndarray  # [arms] m
    rot_err: np.ndarray  # [arms] rad
    penetration: float  # m below the clearance of the worst robot pair (0 = clear)
    merit: float  # the weighted squared pose errors and clearance violations the solve minimised


@ARM_IK.register("dls_collision")
class CollisionAwareIK:
    def __init__(self, damping: float = 1e-4, posture_weight: float = 0.1, max_iters: int = 100,
                 tol_pos: float = 1e-3, tol_rot: float = 5e-3, max_step: float = 0.2, first_frame_seeds: int = 24,
                 restarts: int = 6, seed_spread: float = 0.8, max_frame_step: float = 0.3, clearance: float = 0.005,
                 activation: float = 0.04, collision_weight: float = 10.0, continuity_weight: float = 0.01,
                 seed: int = 0):
        self.damping, self.posture_weight, self.max_iters = damping, posture_weight, max_iters
        self.tol_pos, self.tol_rot, self.max_step = tol_pos, tol_rot, max_step
        self.first_frame_seeds, self.restarts, self.seed_spread = first_frame_seeds, restarts, seed_spread
        self.max_frame_step, self.clearance, self.activation = max_frame_step, clearance, activation
        self.collision_weight, self.continuity_weight, self.seed = collision_weight, continuity_weight, seed

    # -- the interface ------------------------------------------------------------------------------------
    def solve(self, robot: IKRobot, base_poses, q_init=None) -> ArmMotion:
        """One arm on its own (no scene, so no collision avoidance)."""
        return self._solve([robot], [base_poses], None, [q_init])[0]

    def solve_scene(self, scene, robots: list[IKRobot], base_poses: list, q: np.ndarray,
                    q_init=None) -> list[ArmMotion]:
        """All ``robots`` (``IKRobot.name`` = their scene names) jointly, clear of the table and each other.

        ``base_poses[i]`` [T,4,4] world targets of robot i's palm; ``q`` [T, nu] the full-body trajectory in
        actuator order with the hands' joints filled in (the arms' columns are ignored).
        """
        collider = SceneCollider(scene, [r.name for r in robots], self.activation)
        return self._solve(robots, base_poses, (collider, np.asarray(q)), q_init)

    # -- per trajectory -------------------------------------------------------------------------------------
    def _solve(self, robots, base_poses, scene_q, q_init) -> list[ArmMotion]:
        arms = [_Arm.build(r) for r in robots]
        collider, q_full = scene_q if scene_q is not None else (None, None)
        q_init = q_init if q_init is not None else [None] * len(arms)
        rng = np.random.default_rng(self.seed)
        T, n = len(base_poses[0]), len(arms)
        out_q = np.zeros((T, n, arms[0].model.nq))
        pos, rot, pose_ok = np.zeros((T, n)), np.zeros((T, n)), np.zeros((T, n), bool)
        res, goal = None, [None] * n
        for t in range(T):
            if collider is not None:
                collider.set_posture(q_full[t])
            targets = [a.target(P[t]) for a, P in zip(arms, base_poses)]
            if res is None:
                res, pose_ok[t] = self._first_frame(arms, targets, collider, q_init, rng)
            else:
                res, pose_ok[t] = self._next_frame(arms, targets, res, collider, rng, goal)
            out_q[t], pos[t], rot[t] = np.stack(res.qs), res.pos_err, res.rot_err
        ok = self._ok(pos, rot)
        return [ArmMotion(q=out_q[:, i], pos_err=pos[:, i], rot_err=rot[:, i], reachable=ok[:, i],
                          tradeoff=pose_ok[:, i] & ~ok[:, i]) for i in range(n)]

    def _ok(self, pe, re) -> np.ndarray:
        return (np.asarray(pe) <= self.tol_pos) & (np.asarray(re) <= self.tol_rot)

    def _first_frame(self, arms, targets, collider, q_init, rng):
        """Per arm the seeded pose solution nearest home (the robots start there), then the collision
        stage. Returns (result, whether each arm's pose alone converged)."""
        qs = [a.q_home.copy() if q0 is None else np.asarray(q0, float) for a, q0 in zip(arms, q_init)]
        pose_ok = np.zeros(len(arms), bool)
        for i, a in enumerate(arms):
            lo, hi = a.limits
            seeds = [qs[i], a.q_home] + [np.clip(a.q_home + rng.normal(0, self.seed_spread, a.model.nq), lo, hi)
                                         for _ in range(self.first_frame_seeds)]
            best, lowest = self._best_seed(arms, targets, qs, i, seeds, (lo, hi), a.q_home, collider)
            qs[i], pose_ok[i] = (lowest, False) if best is None else (best, True)
        return self._iterate(arms, targets, qs, [a.limits for a in arms], collider), pose_ok

    def _next_frame(self, arms, targets, prev: _Result, collider, rng, goal):
        """The pose alone from the previous frame inside the step box, with restarts for the arms where
        that fails; then the collision stage from the previous frame and, where that must trade pose
        for clearance, also from the pose solution: the better compromise wins. Returns (result,
        whether each arm's pose alone converged inside the box); ``goal`` is updated in place."""
        q_prev = prev.qs
        boxes = [self._box(a, q) for a, q in zip(arms, q_prev)]
        pose = self._iterate(arms, targets, q_prev, boxes, None)
        qs, pose_ok = list(pose.qs), self._ok(pose.pos_err, pose.rot_err)
        for i in range(len(arms)):
            if pose_ok[i]:
                goal[i] = None
            else:
                qs[i], goal[i], pose_ok[i] = self._recover(arms, targets, qs, i, q_prev[i], boxes[i], collider,
                                                           rng, goal[i])
        if collider is None:
            return self._iterate(arms, targets, qs, boxes, None), pose_ok
        # from the previous frame the arms slide along the obstacles; from the pose solution they climb
        # out of the overlap to the nearest compromise: either can be the better one
        best, best_cost = None, np.inf
        for start in (list(q_prev), qs):
            res = self._iterate(arms, targets, start, boxes, collider)
            cost = res.merit + self.continuity_weight * sum(float((q - p) @ (q - p)) for q, p in zip(res.qs, q_prev))
            if cost < best_cost:
                best, best_cost = res, cost
            if res.penetration == 0 and self._ok(res.pos_err, res.rot_err).all():
                return best, pose_ok
        return best, pose_ok

    def _recover(self, arms, targets, qs, i, q_prev, box, collider, rng, goal):
        """Arm i's pose did not converge from the previous frame: seeded restarts inside the box, the
        nearest within the tolerances winning; failing that, a step towards the nearest solution
        outside the box (kept as ``goal`` for the next frames). Returns (start, goal, whether the
        pose alone is reachable at all: if so, not reaching it is the step limit's or the clearance's doing)."""
        a = arms[i]
        lo, hi = a.limits
        if goal is not None:  # still on the way to last frame's goal: follow it, it moves with the target
            g = self._iterate([a], [targets[i]], [goal], [(lo, hi)], None)
            if self._ok(g.pos_err, g.rot_err)[0]:
                return np.clip(g.qs[0], *box), g.qs[0], True
        seeds = [np.clip(q_prev + rng.normal(0, self.max_frame_step / 2, a.model.nq), *box)
                 for _ in range(self.restarts)]
        best, _ = self._best_seed(arms, targets, qs, i, seeds, box, q_prev, collider)
        if best is not None:
            return best, None, True
        seeds = [a.q_home] + [np.clip(q_prev + rng.normal(0, self.seed_spread, a.model.nq), lo, hi)
                              for _ in range(self.restarts)]
        goal, _ = self._best_seed(arms, targets, qs, i, seeds, (lo, hi), q_prev, collider)
        if goal is None:
            return qs[i], None, False
        return np.clip(goal, *box), goal, True

    def _box(self, arm, q) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = arm.limits
        return np.maximum(lo, q - self.max_frame_step), np.minimum(hi, q + self.max_frame_step)

    def _best_seed(self, arms, targets, qs, i, seeds, box, q_ref, collider):
        """Solve arm i's pose from each seed (without collision rows: cheap). Returns (among those within
        the tolerances the one nearest ``q_ref``, a penetration of the table or the other arms counting
        1 rad per cm, or None; the lowest-error one)."""
        cands = []
        for s in seeds:
            r = self._iterate([arms[i]], [targets[i]], [s], [box], None)
            cands.append((r.qs[0], r.pos_err[0], r.rot_err[0]))
        lowest = min(cands, key=lambda c: c[1] + 0.1 * c[2])[0]
        ok = [c[0] for c in cands if self._ok(c[1], c[2])]
        if not ok:
            return None, lowest

        def cost(q):
            pen = 0.0
            if collider is not None:
                c = collider.query(qs[:i] + [q] + qs[i + 1:], jacobian=False)
                pen = max(0.0, self.clearance - c.dist.min()) if len(c.dist) else 0.0
            return float(np.linalg.norm(q - q_ref)) + 100.0 * pen

        return min(ok, key=cost), lowest

    # -- per frame: damped least squares over all arms' joints --------------------------------------------
    def _iterate(self, arms, targets, qs, boxes, collider) -> _Result:
        """Damped Gauss-Newton on the pose errors and the clearance violations, with a backtracking line
        search on their weighted sum: contacts appear and vanish between iterations, and without it
        the steps chatter between them."""
        qs = [np.clip(np.asarray(q, float), *b) for q, b in zip(qs, boxes)]
        sizes = np.cumsum([0] + [a.model.nq for a in arms])
        stop_p, stop_r = 0.1 * self.tol_pos, 0.1 * self.tol_rot  # converge well inside the tolerances
        tasks, con = self._evaluate(arms, targets, qs, collider, jacobian=True)
        for _ in range(self.max_iters):
            clear = con is None or not len(con.dist) or con.dist.min() >= self.clearance - 1e-4
            if clear and all(pe < stop_p and re < stop_r for _, _, pe, re in tasks):
                break
            v = self._step(arms, qs, tasks, con, sizes, boxes)
            # one scale for all arms: shortening one arm's part alone turns the step off the descent
            longest = max(np.linalg.norm(v[sizes[k]:sizes[k + 1]]) for k in range(len(arms)))
            merit, alpha = self._merit(tasks, con), min(1.0, self.max_step / max(longest, 1e-12))
            for _ls in range(6):
                trial = [np.clip(q + alpha * v[sizes[k]:sizes[k + 1]], *b) for k, (q, b) in enumerate(zip(qs, boxes))]
                t_tasks, t_con = self._evaluate(arms, targets, trial, collider, jacobian=False)
                if self._merit(t_tasks, t_con) <= merit + 1e-12:
                    break
                alpha *= 0.5
            else:
                break  # no descent along the step: settled where the pose and the clearances balance
            step = max(np.abs(a - b).max() for a, b in zip(trial, qs))
            qs = trial
            tasks, con = self._evaluate(arms, targets, qs, collider, jacobian=True)
            if step < 1e-6:
                break
        dmin = float(con.dist.min()) if con is not None and len(con.dist) else np.inf
        return _Result(qs, np.array([t[2] for t in tasks]), np.array([t[3] for t in tasks]),
                       max(0.0, self.clearance - dmin), self._merit(tasks, con))

    def _evaluate(self, arms, targets, qs, collider, jacobian: bool):
        tasks = [a.task(q, T) for a, q, T in zip(arms, qs, targets)]
        return tasks, (collider.query(qs, jacobian=jacobian) if collider is not None else None)

    def _merit(self, tasks, con) -> float:
        m = sum(float(err @ err) for err, _, _, _ in tasks)
        if con is not None and len(con.dist):
            m += self.collision_weight ** 2 * float((np.maximum(0.0, self.clearance - con.dist) ** 2).sum())
        return m

    def _step(self, arms, qs, tasks, con: Contacts | None, sizes, boxes) -> np.ndarray:
        """One damped Gauss-Newton step over all arms' joints: pose rows, then the rows of the contacts
        inside the clearance (and of any the step would push inside: a poor man's active set), with
        the joints a step would push through their box held still (clipping them afterwards would turn
        the step off its descent direction)."""
        n = sizes[-1]
        J, e = np.zeros((6 * len(arms), n)), np.zeros(6 * len(arms))
        posture = np.zeros(n)
        for k, (a, q, (err, Jk, _, _)) in enumerate(zip(arms, qs, tasks)):
            J[6 * k:6 * k + 6, sizes[k]:sizes[k + 1]] = Jk
            e[6 * k:6 * k + 6] = -err
            posture[sizes[k]:sizes[k + 1]] = self.posture_weight * (a.q_home - q)
        q, lo, hi = (np.concatenate(x) for x in (qs, [b[0] for b in boxes], [b[1] for b in boxes]))
        has_con = con is not None and len(con.dist) > 0
        active = con.dist < self.clearance if has_con else None
        free, w = np.ones(n, bool), self.collision_weight
        for _ in range(4):
            M, r = J, e
            if has_con:
                M = np.vstack([J, w * con.A[active]])
                r = np.concatenate([e, w * (self.clearance - con.dist[active])])
            v = np.zeros(n)
            v[free] = self._dls(M[:, free], r, posture[free])
            blocked = free & (((q <= lo + 1e-9) & (v < 0)) | ((q >= hi - 1e-9) & (v > 0)))
            new = ~active & (con.dist + con.A @ v < self.clearance) if has_con else np.zeros(0, bool)
            if not blocked.any() and not new.any():
                break
            free &= ~blocked
            if has_con:
                active |= new
        return v

    def _dls(self, M, r, posture) -> np.ndarray:
        v = M.T @ np.linalg.solve(M @ M.T + self.damping * np.eye(len(M)), r)
        # the posture pull in the exact null space of M: a damped projector would leak it into the tasks
        return v + posture - np.linalg.pinv(M, rcond=1e-3) @ (M @ posture)
