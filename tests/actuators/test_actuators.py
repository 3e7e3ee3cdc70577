import math

import numpy as np
import torch

from demobot.actuators.dc_motor import DCMotor
from demobot.actuators.ideal_pd import IdealPD
from demobot.scene.info import SceneInfo


def _info(nu=2, kp=(10.0, 2.0), kd=(1.0, 0.1), effort=(5.0, 0.7), velocity=(2.0, 7.0)):
    z = np.zeros(nu)
    return SceneInfo(robots=[], objects=[], table_top=0.0, home_qpos=z, kp=np.array(kp), kd=np.array(kd),
                     effort=np.array(effort), velocity=np.array(velocity), joint_range=np.zeros((nu, 2)),
                     actuator_qpos_adr=np.arange(nu), actuator_dof_adr=np.arange(nu))


def test_ideal_pd_on_a_known_state():
    a = IdealPD(_info(), num_worlds=1)
    q, qd, q_des = torch.tensor([[0.1, 0.0]]), torch.tensor([[0.5, 1.0]]), torch.tensor([[0.3, 0.2]])
    tau = a.torque(q, qd, q_des)
    assert torch.allclose(tau, torch.tensor([[10 * 0.2 - 1 * 0.5, 2 * 0.2 - 0.1 * 1.0]]))
    assert torch.allclose(a.torque(q, qd, q_des + 10), torch.tensor([[5.0, 0.7]]))  # clipped at the effort limit


def test_dc_motor_equations_with_fixed_parameters():
    a = DCMotor(_info(), num_worlds=1, generator=torch.Generator().manual_seed(0))
    for k, v in {"alpha_p": 1.1, "alpha_d": 0.9, "bias": 0.05, "nu": 0.5, "gamma": 0.95}.items():
        a.params[k].fill_(v)
    q, q_des = torch.tensor([[0.0, 0.0]]), torch.tensor([[0.1, 0.1]])
    # at rest: tau_des = 1.1 kp (0.1 - 0.05); below stall torque so no clipping; times gamma
    tau = a.torque(q, torch.zeros(1, 2), q_des)
    assert torch.allclose(tau, 0.95 * 1.1 * torch.tensor([[10.0, 2.0]]) * 0.05)
    # turning forward at 75 % of no-load speed: tau_max = effort/(1-nu) (1 - 0.75) = 0.5 effort
    qd = torch.tensor([[1.5, 5.25]])
    big = a.torque(q, qd, q_des + 100)
    assert torch.allclose(big, 0.95 * 0.5 * torch.tensor([[5.0, 0.7]]), atol=1e-6)
    # below nu the stall torque is the limit; braking torque stays available at speed
    assert torch.allclose(a.torque(q, torch.tensor([[0.2, 0.7]]), q_des + 100), 0.95 * torch.tensor([[5.0, 0.7]]))
    assert torch.allclose(a.torque(q, qd, q_des - 100), -0.95 * torch.tensor([[5.0, 0.7]]))


def test_dc_motor_resamples_per_joint_per_world_within_the_report_ranges():
    a = DCMotor(_info(), num_worlds=500, generator=torch.Generator().manual_seed(1))
    p = a.params
    assert p["alpha_p"].min() >= 0.9 and p["alpha_p"].max() <= 1.1
    assert p["bias"].min() >= -0.1 and p["bias"].max() <= 0.1 and p["bias"].std() > 0.05
    assert p["nu"].min() >= 1 / 3 - 1e-6 and p["nu"].max() <= 2 / 3 + 1e-6
    before = p["gamma"].clone()
    a.resample(torch.tensor([3]))
    changed = (p["gamma"] != before).any(1)
    assert changed.tolist().count(True) == 1 and bool(changed[3])
    assert math.isclose(float(p["alpha_d"].mean()), 1.0, abs_tol=0.02)
