"""What sync's prior asks of the left robot (the base's) through the insert: a_demo's left arm and hand targets
t s into the insert less those at the pre-insert's end (norm over joints, rad, and the largest joint), and where
those targets put the left palm (forward kinematics of the targets alone, mm in world axes, against the palm at
the pre-insert's end). The demo's base hardly moves between the two goals (0.1, -2.0, -0.1 mm,
gpu_session37/base_drift_10504.txt), so a prior palm that goes down in the insert takes the base down with it.

    [PROCESSED=.bench/processed_sync_smooth] python docs/results/sync_grip_session38/left_prior.py
"""
import os
import sys
from pathlib import Path

import mujoco
import numpy as np
import torch

R = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(R / "sync_grasp_session11"))
sys.path.insert(0, str(R / "gpu_session32"))
from insert import INSERT, PRE_INSERT  # noqa: E402
from lift_trace import make  # noqa: E402


def palm_at(sim, robot, q: np.ndarray) -> np.ndarray:
    """The palm's world position with the robot's joints at q (the other joints as the world holds them)."""
    d = mujoco.MjData(sim.model)
    d.qpos[:] = sim.datas[0].qpos
    d.qpos[robot.qpos_adr] = q
    mujoco.mj_kinematics(sim.model, d)
    return d.xpos[robot.palm_body].copy()


def main() -> None:
    env, _ = make(os.environ.get("PROCESSED", ".bench/processed_sync_smooth"), ["scene_file=.bench/train_sync_scene.pkl"])
    prior, left = env.prior, env.sim.info.robots[0]
    names, ids = env.sim.info.actuator_joint_names(), list(left.actuator_ids)
    dur = prior.seg_duration
    print(f"segment durations (s): {[round(float(x), 2) for x in dur]}; the left robot: {left.name}")
    end = prior.action(torch.tensor([PRE_INSERT]), torch.tensor([float(dur[PRE_INSERT]) - 1e-3]))[0][ids].numpy()
    p0 = palm_at(env.sim, left, end)
    print("  insert t (s) | arm change (rad, largest) | hand change (rad, largest) | prior palm - pre-insert end's (mm)")
    for t in (0.0, 0.1, 0.2, 0.3, 0.4, 0.6, 1.0, 1.5, float(dur[INSERT]) - 1e-3):
        q = prior.action(torch.tensor([INSERT]), torch.tensor([t]))[0][ids].numpy()
        d = q - end
        arm, hand = d[:left.n_arm], d[left.n_arm:]
        ka, kh = int(np.abs(arm).argmax()), int(np.abs(hand).argmax())
        dp = 1e3 * (palm_at(env.sim, left, q) - p0)
        print(f"  {t:4.2f} | {np.linalg.norm(arm):.3f} ({arm[ka]:+.3f} {names[ids[ka]]}) | {np.linalg.norm(hand):.3f} "
              f"({hand[kh]:+.3f} {names[ids[left.n_arm + kh]]}) | ({dp[0]:6.1f}, {dp[1]:6.1f}, {dp[2]:6.1f})")


if __name__ == "__main__":
    main()
