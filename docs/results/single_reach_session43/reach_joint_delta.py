"""How far from the prior's arm posture the reach target is, for each start offset of reach_offset.py's table: the
demo's palm pose at the reach's keyframe (pinocchio's palm frame at the prior's arm joints there) moved with the peg
(turned by its yaw about the peg's initial position, then shifted by its x, y offset), solved by damped least squares
(pinocchio, `DampedLeastSquaresIK`, from the prior's posture, no pull to home) and compared with the prior's arm
joints: the largest |joint change| (rad) against env.residual_clip (0.25 rad: a = a_demo + clip(residual)), which
joint it is, and whether the solve converged within the joint limits; then, with every joint within the prior's
posture +- the clip (the joint limits narrowed to it) at any of the reach's frames (the prior moves through the
segment and holds its keyframe after), the closest the palm can come to the target: bounded least squares (scipy)
on the position error over delta_reach and the rotation error over delta_reach_rot, so a value under 1 in both
(the table's mm and deg against 10 mm and 15 deg) is a reach the clipped residual can make (a lower bound: the
least-squares optimum can miss a posture that meets both). SWING=1 measures the rotation without its twist about
world z (the peg is axis-symmetric and upright: how far the palm's view of "up" is from the target's), to see what
a reach check blind to the twist would let the clip reach.

    [SWING=1] python docs/results/single_reach_session43/reach_joint_delta.py <reach_offset table>

    python docs/results/single_reach_session43/reach_joint_delta.py docs/results/single_reach_session43/reach_offset_526.txt
"""
import os
import sys

import mujoco
import numpy as np
from hydra import compose, initialize_config_dir

from demobot.envs.prior import load_prior
from demobot.retarget.arm_dls import DampedLeastSquaresIK, IKRobot, arm_model
from demobot import plugin_loader
from demobot.app import CONF_DIR
from demobot.components import build_task
from demobot.scene.scene import Scene

CLIP = 0.25


def main() -> None:
    table = sys.argv[1]
    scene = Scene.load(".bench/train_single_one_step_rigid_scene.pkl")
    info = scene.info
    plugin_loader.load_builtin()
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        task = build_task(compose("config", overrides=["+task=single_one_step"]))
    prior = load_prior(".bench/processed_single_one_step_smooth", task, info.actuator_joint_names())
    r = info.robots[0]
    d = mujoco.MjData(scene.model)
    mujoco.mj_resetDataKeyframe(scene.model, d, 0)
    mujoco.mj_kinematics(scene.model, d)
    T_base, R = np.eye(4), np.zeros(9)
    mujoco.mju_quat2Mat(R, d.xquat[r.base_body])
    T_base[:3, :3], T_base[:3, 3] = R.reshape(3, 3), d.xpos[r.base_body]
    robot = IKRobot(r.arm, r.hand, T_base, name=r.name)
    pin, model, fid, _ = arm_model(robot)
    data = model.createData()
    key = int(prior.seg_end[0])  # the reach's keyframe
    q_arm = prior.q[key].double().numpy()[r.actuator_ids[:r.n_arm]]
    pin.framesForwardKinematics(model, data, q_arm)
    T_palm = T_base @ data.oMf[fid].homogeneous  # world
    peg = info.object(task.segments[0].objects[0])
    c = np.asarray(peg.init_pos, float)
    ik = DampedLeastSquaresIK(posture_weight=0.0, restarts=0)
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    # the prior's arm postures through the reach, every 5th frame to its keyframe (the segment's later time holds it)
    frames = list(range(int(prior.seg_start[0]), key, 5)) + [key]
    q_frames = [prior.q[f].double().numpy()[r.actuator_ids[:r.n_arm]] for f in frames]
    rows = [ln.split("|") for ln in open(table) if ln.strip()[:1].isdigit()]
    print(f"{table}: the reach target moved with each world's peg offset, solved from the prior's arm posture at frame "
          f"{key}; world | offset x, y (mm), yaw (deg) | met (reach_offset) | largest |dq| (rad) | joint | converged | "
          f"within the clip: palm off the target (mm) | (deg) | within both thresholds")
    big = []
    for row in rows:
        w = int(row[0])
        x, y, yaw = (float(v) for v in row[1].split())
        met = int(row[3])
        a = np.radians(yaw)
        Rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
        T = np.eye(4)
        T[:3, :3] = Rz @ T_palm[:3, :3]
        T[:3, 3] = c + Rz @ (T_palm[:3, 3] - c) + np.array([x, y, 0]) * 1e-3
        sol = ik.solve(robot, [T], q_init=q_arm)
        dq = sol.q[0] - q_arm
        j = int(np.argmax(np.abs(dq)))
        pos_err, rot_err = _closest_within_clip(pin, model, data, fid, pin.SE3(np.linalg.inv(T_base) @ T), q_frames, lo, hi)
        ok = pos_err < 0.01 and rot_err < 0.26
        big.append((met, float(np.abs(dq).max()), bool(sol.reachable[0]), ok))
        print(f"  {w:3d} | {x:+6.1f} {y:+6.1f} {yaw:+5.1f} | {met} | {np.abs(dq).max():.3f} | {r.joint_names[j]} | "
              f"{bool(sol.reachable[0])} | {1e3 * pos_err:.1f} | {np.degrees(rot_err):.1f} | {int(ok)}")
    big = np.array(big)
    for name, sel in (("met", big[:, 0] == 1), ("not met", big[:, 0] == 0)):
        print(f"  {name}: {int(sel.sum())} worlds, median largest |dq| {np.median(big[sel, 1]):.3f} rad, "
              f"{int((big[sel, 1] > CLIP).sum())} past the {CLIP}-rad clip in the free solve, "
              f"{int(big[sel, 3].sum())} within both thresholds with every joint inside the clip")


def _closest_within_clip(pin, model, data, fid, target, q_frames, lo, hi) -> tuple[float, float]:
    """(m, rad) the palm's smallest position and rotation error to ``target`` (base frame) over postures within
    +- CLIP of any of ``q_frames``, by the weighted sum of squares (position over 1 cm, rotation over 0.26 rad)."""
    from scipy.optimize import least_squares

    swing = os.environ.get("SWING") == "1"
    up_target = target.rotation.T @ np.array([0.0, 0.0, 1.0])  # the base frame's z is world z (the arm stands upright)

    def err(q):
        pin.framesForwardKinematics(model, data, q)
        e = pin.log(data.oMf[fid].actInv(target)).vector
        if swing:  # the angle between where "up" is in the palm's frame and in the target's, as a rotation vector
            up = data.oMf[fid].rotation.T @ np.array([0.0, 0.0, 1.0])
            c = np.cross(up_target, up)
            e[3:] = c / max(np.linalg.norm(c), 1e-12) * np.arctan2(np.linalg.norm(c), up_target @ up)
        return np.concatenate([e[:3] / 0.01, e[3:] / 0.26])

    best = (np.inf, np.inf, np.inf)
    for q0 in q_frames:
        b_lo, b_hi = np.maximum(lo, q0 - CLIP), np.minimum(hi, q0 + CLIP)
        sol = least_squares(err, np.clip(q0, b_lo, b_hi), bounds=(b_lo, b_hi))
        e = err(sol.x)
        p, rot = 0.01 * np.linalg.norm(e[:3]), 0.26 * np.linalg.norm(e[3:])
        if max(p / 0.01, rot / 0.26) < best[0]:
            best = (max(p / 0.01, rot / 0.26), p, rot)
    return best[1], best[2]


if __name__ == "__main__":
    main()
