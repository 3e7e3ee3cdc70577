"""``retargeter=fingertip_ik``: report eq. 2, MANO joints -> Allegro joints + floating base pose.

Per frame, a Levenberg-Marquardt solve with pinocchio on the example-robot-data Allegro URDF (with a
free-flyer base) minimises the weighted distances between robot keypoints and the human's, the
human hand first scaled about its wrist to the robot's size: along the fingers and the palm normal
by the ratio of wrist-to-middle-fingertip chain lengths (pose-invariant), across the palm by the
ratio of the index-to-ring knuckle spans (Allegro's fingers are twice as far apart as a person's). Fingertips weigh most; the little finger has no Allegro counterpart.
Where the person's fingertip rests on an object the hand holds, its target is that object's surface instead
(``contact``, contact_anchors.py): scaling about the wrist would move it off the object.
Each frame is solved from the previous solution (pulled towards it: smoothness) and from a Kabsch
fit of the palm (wrist, knuckles, thumb base) to that frame, keeping the better; joint limits are
enforced by clipping every step.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from demobot.hands.keypoints import palm_axes
from demobot.retarget.registry import RETARGETER

# (human OpenPose index, Allegro frame, offset in that frame, weight)
# Weights measured on the synthetic sync demo: heavier wrist/knuckle terms (or any thumb-base term)
# pull the fingertips off by 1-3 cm, since Allegro's palm is not a scaled human palm.
_WRIST = (0, "palm_link", (0.0, 0.0, -0.095), 0.1)  # the Allegro palm frame sits at the knuckle line
_PAIRS = [
    _WRIST,
    (5, "link_1.0", (0, 0, 0), 0.05), (9, "link_5.0", (0, 0, 0), 0.05), (13, "link_9.0", (0, 0, 0), 0.05),
    (4, "link_15.0_tip", (0, 0, 0), 1.0), (8, "link_3.0_tip", (0, 0, 0), 1.0),
    (12, "link_7.0_tip", (0, 0, 0), 1.0), (16, "link_11.0_tip", (0, 0, 0), 1.0),
]
_TIPS = slice(4, 8)  # rows of _PAIRS that are fingertips: thumb, index, middle, ring
_THUMB_BASE = (2, "link_14.0")  # only for the first frame's orientation: knuckles alone are nearly a line
_MIDDLE_CHAIN_HUMAN = (0, 9, 10, 11, 12)


@dataclass
class HandMotion:
    q: np.ndarray  # [T,16] Allegro joints, URDF order
    joint_names: list
    base: np.ndarray  # [T,4,4] pose of the palm_link frame in the world
    tip_err: np.ndarray  # [T,4] m, robot fingertip to its target (thumb, index, middle, ring): the scaled
    # human fingertip, or where the person touches an object, the contact anchor (contact_anchors.py)
    scale: float  # human -> robot size factor
    contact_weight: np.ndarray | None = None  # [T,4] how much each tip target was moved onto an object (0 = scaled)
    tips: np.ndarray | None = None  # [T,4,3] the robot fingertips as solved (world)


def _skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def _kabsch(P, Q):
    """R, t minimising ||R P + t - Q||."""
    pc, qc = P.mean(0), Q.mean(0)
    U, _, Vt = np.linalg.svd((P - pc).T @ (Q - qc))
    D = np.diag([1, 1, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    return R, qc - R @ pc


@RETARGETER.register("fingertip_ik")
class FingertipIK:
    def __init__(self, iters: int = 100, damping: float = 1e-4, smooth: float = 1e-3, scale: float | None = None,
                 retry_above: float = 0.015, contact: dict | None = None):
        self.iters, self.damping, self.smooth, self.scale = iters, damping, smooth, scale
        self.retry_above = retry_above
        self.contact = dict(contact) if contact else None  # contact_anchors.tip_anchors(near, far, offset)

    @staticmethod
    def _scaled(x: np.ndarray, idx, along: float, across: float) -> np.ndarray:
        """Human keypoints ``idx`` of one frame scaled about the wrist: ``across`` the palm, ``along`` otherwise."""
        A = palm_axes(x)
        local = (x[idx] - x[0]) @ A
        return x[0] + (local * np.array([along, across, along])) @ A.T

    def _model(self, hand: str):
        import pinocchio as pin

        from demobot.robots.urdf import load_urdf

        model = pin.buildModelFromXML(ET.tostring(load_urdf(hand), encoding="unicode"), pin.JointModelFreeFlyer())
        return pin, model

    def retarget(self, joints3d, hand: str, objects: dict | None = None, floor: float | None = None) -> HandMotion:
        """``objects``: name -> (mesh, poses [T,4,4]) this hand may hold; with ``contact`` set, fingertips
        the person rests on one of them are retargeted onto its surface (contact_anchors.py), kept above
        the table top ``floor``."""
        pin, model = self._model(hand)
        data = model.createData()
        X = np.asarray(joints3d, dtype=float)  # [T,21,3] world
        frames = [model.getFrameId(p[1]) for p in _PAIRS]
        offsets = [np.asarray(p[2], float) for p in _PAIRS]
        w = np.repeat(np.sqrt([p[3] for p in _PAIRS]), 3)
        q = pin.neutral(model)
        pin.framesForwardKinematics(model, data, q)

        def points(q):
            pin.framesForwardKinematics(model, data, q)
            return np.array([data.oMf[f].act(o) for f, o in zip(frames, offsets)])

        rest = points(q)
        human_len = np.mean(sum(np.linalg.norm(X[:, a] - X[:, b], axis=-1)
                                for a, b in zip(_MIDDLE_CHAIN_HUMAN[:-1], _MIDDLE_CHAIN_HUMAN[1:])))
        # the Allegro middle chain is straight at rest: wrist point to middle tip is its length
        scale = float(self.scale) if self.scale is not None else float(np.linalg.norm(rest[0] - rest[6]) / human_len)
        # Allegro's knuckles are twice as far apart as a person's: stretch across the palm separately
        across = float(np.linalg.norm(rest[1] - rest[3]) / np.mean(np.linalg.norm(X[:, 5] - X[:, 13], axis=-1)))
        idx = [p[0] for p in _PAIRS]
        targets_all = np.stack([self._scaled(x, idx, scale, across) for x in X])  # [T,9,3]
        contact_w = np.zeros((len(X), 4))
        if self.contact and objects:
            from demobot.retarget.contact_anchors import tip_anchors

            human_tips = X[:, [_PAIRS[k][0] for k in range(_TIPS.start, _TIPS.stop)]]
            contact_w, anchor = tip_anchors(human_tips, objects, floor=floor, **self.contact)
            targets_all[:, _TIPS] += contact_w[..., None] * (anchor - targets_all[:, _TIPS])
        if floor is not None:  # a scaled fingertip (Allegro's ring sits far out) must not be asked into the table
            lift = self.contact["offset"] if self.contact else 0.0
            targets_all[:, _TIPS, 2] = np.maximum(targets_all[:, _TIPS, 2], floor + lift)
        thumb = data.oMf[model.getFrameId(_THUMB_BASE[1])].translation
        human0 = np.concatenate([targets_all[0, :4], self._scaled(X[0], [_THUMB_BASE[0]], scale, across)])
        R0, t0 = _kabsch(np.concatenate([rest[:4], thumb[None]]), human0)
        q[:7] = pin.SE3ToXYZQUAT(pin.SE3(R0, t0))
        lo, hi = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
        rest_frame = np.concatenate([rest[:4], thumb[None]])
        out_q, bases, errs, tips = [], [], [], []
        q_prev = q.copy()

        def solve(q, target, q_prev):
            for _ in range(self.iters):
                P = points(q)
                r = ((P - target).reshape(-1)) * w
                pin.computeJointJacobians(model, data, q)
                J = []
                for f, o in zip(frames, offsets):
                    Jf = pin.getFrameJacobian(model, data, f, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
                    J.append(Jf[:3] - _skew(data.oMf[f].rotation @ o) @ Jf[3:])
                J = np.concatenate(J) * w[:, None]
                H = J.T @ J + (self.damping + self.smooth) * np.eye(model.nv)
                v = -np.linalg.solve(H, J.T @ r + self.smooth * pin.difference(model, q_prev, q))
                q_new = pin.integrate(model, q, v)
                q_new[7:] = np.clip(q_new[7:], lo, hi)
                # converged when the step, or what the joint limits leave of it, vanishes: a joint held
                # at its limit keeps v large while q no longer moves (a fixed point of the iteration)
                moved = np.linalg.norm(pin.difference(model, q, q_new))
                q = q_new
                if np.linalg.norm(v) < 1e-7 or moved < 1e-7:
                    break
            res = (points(q) - target).reshape(-1) * w
            return q, float(res @ res)

        for t, target in enumerate(targets_all):
            # from the previous solution, and from this frame's palm fit (a warm start can drift into
            # a flipped palm that the fingertip terms alone do not undo); keep the better
            human = np.concatenate([target[:4], self._scaled(X[t], [_THUMB_BASE[0]], scale, across)])
            R, p = _kabsch(rest_frame, human)
            fresh = q_prev.copy()
            fresh[:7] = pin.SE3ToXYZQUAT(pin.SE3(R, p))
            q, cost = min((solve(q_prev.copy(), target, q_prev), solve(fresh, target, q_prev)), key=lambda x: x[1])
            P = points(q)
            if np.linalg.norm(P[_TIPS] - target[_TIPS], axis=-1).max() > self.retry_above:
                # the thumb's cost has several basins: try it from the ends and middle of its range too
                for frac in (0.1, 0.5, 0.9):
                    start = q.copy()
                    start[7 + 12:] = lo[12:] + frac * (hi[12:] - lo[12:])
                    cand = solve(start, target, q_prev)
                    if cand[1] < cost:
                        q, cost = cand
                P = points(q)
            errs.append(np.linalg.norm(P[_TIPS] - target[_TIPS], axis=-1))
            tips.append(P[_TIPS])
            bases.append(pin.XYZQUATToSE3(q[:7]).homogeneous)
            out_q.append(q[7:].copy())
            q_prev = q.copy()
        names = [model.names[j] for j in range(2, model.njoints)]
        return HandMotion(q=np.array(out_q), joint_names=names, base=np.array(bases), tip_err=np.array(errs),
                          scale=scale, contact_weight=contact_w, tips=np.array(tips))
