"""``actuator=dc_motor``: the report's randomized physics-based actuation model (sec. 4.2).

    tau_des = K'p (q_des - (q + b)) + K'd (qd_des - qd),  K'p = a_p Kp, K'd = a_d Kd
    tau_applied = gamma * clip(tau_des, tau_min(w), tau_max(w))

with a_p, a_d ~ U(0.9, 1.1), bias b ~ U(-0.1, 0.1) rad, gamma ~ U(0.9, 1.1) and the DC motor's
torque-speed line through tau_stall / (1 - nu), nu ~ U(1/3, 2/3): full stall torque up to the
normalised speed nu, then falling linearly to zero at the no-load speed w_max. All drawn per joint
per world at every episode start (:meth:`resample`).

The report prints |w| in both bounds; with |w|, tau_min(w) = -tau_stall/(1-nu)(1+|w|/w_max) never
binds once clipped to the stall torque. We use signed w, as the torque-speed line of a DC motor (and
Isaac Lab's DCMotor) has it: a joint turning forward loses forward torque and keeps braking torque.
"""
from __future__ import annotations

import torch

from demobot.actuators.base import Actuator
from demobot.actuators.registry import ACTUATOR
from demobot.utils.rng import rand
from demobot.utils.worlds import world_mask


@ACTUATOR.register("dc_motor")
class DCMotor(Actuator):
    def __init__(self, info, num_worlds, device="cpu", generator=None, kp_scale=1.0, kd_scale=1.0,
                 gain_range=(0.9, 1.1), bias_range=(-0.1, 0.1), nu_range=(1 / 3, 2 / 3), strength_range=(0.9, 1.1)):
        super().__init__(info, num_worlds, device, generator, kp_scale, kd_scale)
        self.ranges = {"alpha_p": gain_range, "alpha_d": gain_range, "bias": bias_range, "nu": nu_range,
                       "gamma": strength_range}
        nu = len(self.kp)
        self.params = {k: torch.empty(num_worlds, nu, device=self.device) for k in self.ranges}
        self.resample()

    def resample(self, world_ids=None):
        """New per-episode parameters where the mask (or index list) says; all worlds for None.

        Drawn for every world and written through a mask: no index list, so nothing waits for the device."""
        mask = None if world_ids is None else world_mask(world_ids, self.num_worlds, self.device)[:, None]
        for k, (lo, hi) in self.ranges.items():
            value = lo + (hi - lo) * rand(self.num_worlds, len(self.kp), generator=self.generator, device=self.device)
            self.params[k].copy_(value if mask is None else torch.where(mask, value, self.params[k]))  # in place

    def torque(self, q, qd, q_des, qd_des=None):
        p = self.params
        qd_des = torch.zeros_like(qd) if qd_des is None else qd_des
        tau = p["alpha_p"] * self.kp * (q_des - (q + p["bias"])) + p["alpha_d"] * self.kd * (qd_des - qd)
        sat = self.effort / (1 - p["nu"])
        speed = qd / self.velocity
        tau_max = (sat * (1 - speed)).clamp(min=0.0).minimum(self.effort)
        tau_min = (sat * (-1 - speed)).clamp(max=0.0).maximum(-self.effort)
        return p["gamma"] * torch.maximum(torch.minimum(tau, tau_max), tau_min)

    def state_dict(self):
        return {k: v.clone() for k, v in self.params.items()}

    def load_state_dict(self, state):
        for k, v in state.items():
            self.params[k].copy_(v)
