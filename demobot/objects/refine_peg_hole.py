"""``pose_refiner=peg_hole``: the report's task-aware refinement for peg-in-hole assembly (sec. 3.1, 4.2).

Where the task says the parts are assembled (from the start of segment ``task.assembly.from`` on),
the peg's pose in each frame is corrected by a small rigid motion delta that minimises

    f_task = w_axis  sum_{p in peg axis ends} || perp. offset of p from the hole's axis line ||^2  (co-linearity)
           + w_end   || peg tip - hole floor ||^2      in frames from the keyframe ``task.assembly.inserted`` on
           + w_data  (||delta_rot||^2 + (||delta_pos|| / 1 cm)^2)   (stay with the measurement)
           + w_smooth sum_t ||delta_t - delta_{t-1}||^2

(the endpoint relative position loss). The base's poses are kept: the hole is the reference.
"""
from __future__ import annotations

import copy

import numpy as np
import torch

from demobot.errors import ConfigError
from demobot.hands.mano import axis_angle_to_matrix
from demobot.objects import make_object
from demobot.objects.registry import POSE_REFINER


def axis_error(peg_poses, hole_poses, peg_axis, hole_axis) -> tuple[np.ndarray, np.ndarray]:
    """Angle (rad) between the peg's and the hole's axes, and the peg tip's offset (m) from the hole's axis line."""
    a_p = peg_poses[:, :3, :3] @ (peg_axis[1] - peg_axis[0])
    a_h = hole_poses[:, :3, :3] @ (hole_axis[1] - hole_axis[0])
    a_p /= np.linalg.norm(a_p, axis=1, keepdims=True)
    a_h /= np.linalg.norm(a_h, axis=1, keepdims=True)
    angle = np.arccos(np.clip(np.abs((a_p * a_h).sum(1)), 0, 1))
    tip = peg_poses[:, :3, :3] @ peg_axis[0] + peg_poses[:, :3, 3]
    c = hole_poses[:, :3, :3] @ hole_axis[0] + hole_poses[:, :3, 3]
    d = tip - c
    perp = d - (d * a_h).sum(1, keepdims=True) * a_h
    return angle, np.linalg.norm(perp, axis=1)


@POSE_REFINER.register("peg_hole")
class PegHoleRefiner:
    def __init__(self, w_axis: float = 1e4, w_end: float = 1e4, w_data: float = 1.0, w_smooth: float = 10.0,
                 iters: int = 300, lr: float = 0.01):
        self.w_axis, self.w_end, self.w_data, self.w_smooth = w_axis, w_end, w_data, w_smooth
        self.iters, self.lr = iters, lr

    def refine(self, tracks, task, keyframes):
        asm = getattr(task, "assembly", None) or {}
        for key in ("peg", "hole", "from"):
            if key not in asm:
                raise ConfigError(f"task '{task.task_name}': pose_refiner=peg_hole needs assembly.{key}")
        peg, hole = asm["peg"], asm["hole"]
        out = {n: copy.deepcopy(t) for n, t in tracks.items()}
        if any(t.frame != "world" for t in tracks.values()):
            raise ValueError("pose_refiner=peg_hole refines world-frame tracks")
        labels = [k.label for k in keyframes]
        frames = [k.frame for k in keyframes]
        if asm["from"] not in labels:
            raise ConfigError(f"task '{task.task_name}': assembly.from '{asm['from']}' is not a keyframe label {labels}")
        seg = labels.index(asm["from"])
        start = frames[seg - 1] + 1 if seg > 0 else 0
        inserted = frames[labels.index(asm["inserted"])] if asm.get("inserted") in labels else None
        place = {o.name: o for o in task.objects}
        peg_axis = make_object(peg, place[peg].shape, **place[peg].params).axis
        hole_axis = make_object(hole, place[hole].shape, **place[hole].params).axis
        P = torch.as_tensor(tracks[peg].poses[start:], dtype=torch.float64)
        B = torch.as_tensor(tracks[hole].poses[start:], dtype=torch.float64)
        F = len(P)
        pa = torch.as_tensor(peg_axis, dtype=torch.float64)
        ha = torch.as_tensor(hole_axis, dtype=torch.float64)
        c_h = B[:, :3, :3] @ ha[0] + B[:, :3, 3]
        floor = c_h
        a_h = B[:, :3, :3] @ (ha[1] - ha[0])
        a_h = a_h / a_h.norm(dim=1, keepdim=True)
        ins = torch.zeros(F, dtype=torch.float64)
        if inserted is not None and inserted >= start:
            ins[inserted - start:] = 1
        delta = torch.zeros(F, 6, dtype=torch.float64, requires_grad=True)
        opt = torch.optim.Adam([delta], lr=self.lr)
        centre = (P[:, :3, :3] @ pa.mean(0) + P[:, :3, 3]).detach()  # rotate about the peg's middle

        def corrected():
            R = axis_angle_to_matrix(delta[:, :3])
            Rn = R @ P[:, :3, :3]
            tn = (R @ (P[:, :3, 3] - centre)[..., None])[..., 0] + centre + delta[:, 3:] * 0.01
            return Rn, tn

        for _ in range(self.iters):
            opt.zero_grad()
            Rn, tn = corrected()
            loss = 0
            for p in pa:
                q = Rn @ p + tn - c_h
                perp = q - (q * a_h).sum(1, keepdim=True) * a_h
                loss = loss + self.w_axis * (perp ** 2).sum(1).mean()
            tip = Rn @ pa[0] + tn
            loss = loss + self.w_end * (ins * ((tip - floor) ** 2).sum(1)).sum() / ins.sum().clamp(min=1)
            loss = loss + self.w_data * (delta ** 2).sum(1).mean()
            loss = loss + self.w_smooth * ((delta[1:] - delta[:-1]) ** 2).sum(1).mean()
            loss.backward()
            opt.step()
        with torch.no_grad():
            Rn, tn = corrected()
        out[peg].poses[start:, :3, :3] = Rn.numpy()
        out[peg].poses[start:, :3, 3] = tn.numpy()
        return out
