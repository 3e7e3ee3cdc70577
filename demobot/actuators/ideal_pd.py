"""``actuator=ideal_pd``: the conventional simulated PD position controller on a perfect torque source."""
from __future__ import annotations

import torch

from demobot.actuators.base import Actuator
from demobot.actuators.registry import ACTUATOR


@ACTUATOR.register("ideal_pd")
class IdealPD(Actuator):
    def torque(self, q, qd, q_des, qd_des=None):
        qd_des = torch.zeros_like(qd) if qd_des is None else qd_des
        tau = self.kp * (q_des - q) + self.kd * (qd_des - qd)
        return torch.maximum(torch.minimum(tau, self.effort), -self.effort)
