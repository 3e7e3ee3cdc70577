"""What the environment reads from the simulator after a step, batched over worlds, in float32."""
from __future__ import annotations

from dataclasses import dataclass

import torch

from demobot.sim.base import BatchedSim
from demobot.utils.rotations import quat_apply


@dataclass
class Readout:
    q: torch.Tensor  # [N, nu] actuated joint positions
    qd: torch.Tensor  # [N, nu]
    palm: torch.Tensor  # [N, R, 3] each robot hand's palm (its end-effector)
    palm_quat: torch.Tensor  # [N, R, 4] its orientation (wxyz, world)
    tips: torch.Tensor  # [N, R, F, 3] fingertips
    kp: dict  # object -> [N, K, 3] keypoints (world)
    com: dict  # object -> [N, 3]
    surface: dict  # object -> [N, P, 3] sampled surface points (world)
    vel: dict  # object -> [N, 6] linear and angular velocity (zeros for a fixed object)
    pos: dict  # object -> [N, 3] body frame origin (world)
    quat: dict  # object -> [N, 4] body frame orientation (wxyz, world)


class SceneReader:
    """Index tables of one scene, and a :meth:`read` that gathers everything the env needs from a sim."""

    def __init__(self, sim: BatchedSim):
        info, dev = sim.info, sim.device
        self.sim, self.info = sim, info
        lng = dict(dtype=torch.long, device=dev)
        self.qpos_adr = torch.as_tensor(info.actuator_qpos_adr, **lng)
        self.dof_adr = torch.as_tensor(info.actuator_dof_adr, **lng)
        self.palm_bodies = torch.as_tensor([r.palm_body for r in info.robots], **lng)
        self.tip_bodies = torch.as_tensor([list(r.fingertip_bodies) for r in info.robots], **lng)
        self.objects = [o.name for o in info.objects]
        self._obj = {o.name: o for o in info.objects}
        self.keypoint_sites = {o.name: torch.as_tensor(o.keypoint_sites, **lng) for o in info.objects}
        self.surface_local = {o.name: torch.as_tensor(o.surface_points, dtype=torch.float32, device=dev)
                              for o in info.objects}
        self.num_keypoints = {o.name: len(o.keypoint_sites) for o in info.objects}

    def read(self) -> Readout:
        sim = self.sim
        qpos, qvel = sim.get("qpos"), sim.get("qvel")
        xpos, xquat, xipos = sim.get("xpos"), sim.get("xquat"), sim.get("xipos")
        sites = sim.get("site_xpos")
        kp, com, surface, vel, obj_pos, obj_quat = {}, {}, {}, {}, {}, {}
        for name, o in self._obj.items():
            pos, quat = xpos[:, o.body].float(), xquat[:, o.body].float()
            obj_pos[name], obj_quat[name] = pos, quat
            kp[name] = sites[:, self.keypoint_sites[name]].float()
            com[name] = xipos[:, o.body].float()
            surface[name] = quat_apply(quat[:, None], self.surface_local[name][None]) + pos[:, None]
            if o.dof_adr is None:
                vel[name] = torch.zeros(sim.num_worlds, 6, device=sim.device)
            else:
                vel[name] = qvel[:, o.dof_adr:o.dof_adr + 6].float()
        return Readout(q=qpos[:, self.qpos_adr].float(), qd=qvel[:, self.dof_adr].float(),
                       palm=xpos[:, self.palm_bodies].float(),
                       palm_quat=xquat[:, self.palm_bodies].float(), tips=xpos[:, self.tip_bodies].float(),
                       kp=kp, com=com, surface=surface, vel=vel, pos=obj_pos, quat=obj_quat)
