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


class ReachArm:
    """One robot's arm at one reach segment of a task's prior: pinocchio's arm model, its base in the world, the
    prior's arm postures through the segment (every 5th frame to its keyframe, which the segment's later time holds)
    and the palm's world pose at the keyframe (the reach target, relative to an object that has not moved)."""

    def __init__(self, scene, prior, robot: int, segment: int):
        r = scene.info.robots[robot]
        d = mujoco.MjData(scene.model)
        mujoco.mj_resetDataKeyframe(scene.model, d, 0)
        mujoco.mj_kinematics(scene.model, d)
        T_base, R = np.eye(4), np.zeros(9)
        mujoco.mju_quat2Mat(R, d.xquat[r.base_body])
        T_base[:3, :3], T_base[:3, 3] = R.reshape(3, 3), d.xpos[r.base_body]
        self.info, self.T_base = r, T_base
        self.robot = IKRobot(r.arm, r.hand, T_base, name=r.name)
        self.pin, self.model, self.fid, _ = arm_model(self.robot)
        self.data = self.model.createData()
        self.key = int(prior.seg_end[segment])
        arm = r.actuator_ids[:r.n_arm]
        self.q_key = prior.q[self.key].double().numpy()[arm]
        frames = list(range(int(prior.seg_start[segment]), self.key, 5)) + [self.key]
        self.q_frames = [prior.q[f].double().numpy()[arm] for f in frames]
        self.pin.framesForwardKinematics(self.model, self.data, self.q_key)
        self.T_palm = T_base @ self.data.oMf[self.fid].homogeneous  # world

    def moved_target(self, centre: np.ndarray, x_mm: float, y_mm: float, yaw_deg: float) -> np.ndarray:
        """[4, 4] world: the keyframe's palm pose moved as the reset moves the object: turned by ``yaw_deg`` about
        the vertical through ``centre`` (the object's initial position), then shifted by x, y."""
        a = np.radians(yaw_deg)
        Rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
        T = np.eye(4)
        T[:3, :3] = Rz @ self.T_palm[:3, :3]
        T[:3, 3] = centre + Rz @ (self.T_palm[:3, 3] - centre) + np.array([x_mm, y_mm, 0]) * 1e-3
        return T

    def closest_within_clip(self, T_world: np.ndarray, swing: bool = False, enough: bool = False) -> tuple[float, float]:
        """(m, rad) the palm's smallest position and rotation error to ``T_world`` over postures within +- CLIP
        of any of the prior's postures in the segment, by the weighted sum of squares (position over 1 cm, rotation
        over 0.26 rad); ``swing``: the rotation without its twist about world z; ``enough``: the first posture
        found within both thresholds, from the keyframe's box on (for a yes or no, not the smallest errors)."""
        from scipy.optimize import least_squares

        pin, model, data, fid = self.pin, self.model, self.data, self.fid
        target = pin.SE3(np.linalg.inv(self.T_base) @ T_world)
        up_target = target.rotation.T @ np.array([0.0, 0.0, 1.0])  # the base frame's z is world z (upright arms)

        def err(q):
            pin.framesForwardKinematics(model, data, q)
            e = pin.log(data.oMf[fid].actInv(target)).vector
            if swing:  # the angle between where "up" is in the palm's frame and in the target's, as a rotation vector
                up = data.oMf[fid].rotation.T @ np.array([0.0, 0.0, 1.0])
                c = np.cross(up_target, up)
                e[3:] = c / max(np.linalg.norm(c), 1e-12) * np.arctan2(np.linalg.norm(c), up_target @ up)
            return np.concatenate([e[:3] / 0.01, e[3:] / 0.26])

        lo, hi = model.lowerPositionLimit, model.upperPositionLimit
        best = (np.inf, np.inf, np.inf)
        for q0 in (self.q_frames[::-1] if enough else self.q_frames):
            b_lo, b_hi = np.maximum(lo, q0 - CLIP), np.minimum(hi, q0 + CLIP)
            sol = least_squares(err, np.clip(q0, b_lo, b_hi), bounds=(b_lo, b_hi))
            e = err(sol.x)
            p, rot = 0.01 * np.linalg.norm(e[:3]), 0.26 * np.linalg.norm(e[3:])
            if max(p / 0.01, rot / 0.26) < best[0]:
                best = (max(p / 0.01, rot / 0.26), p, rot)
            if enough and best[0] < 1.0:
                break
        return best[1], best[2]


def load_task(task_name: str, scene_file: str, processed: str):
    """(scene, task, prior) of ``task_name`` from .bench's files."""
    scene = Scene.load(scene_file)
    plugin_loader.load_builtin()
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        task = build_task(compose("config", overrides=[f"+task={task_name}"]))
    return scene, task, load_prior(processed, task, scene.info.actuator_joint_names())


def main() -> None:
    table = sys.argv[1]
    scene, task, prior = load_task("single_one_step", ".bench/train_single_one_step_rigid_scene.pkl",
                                   ".bench/processed_single_one_step_smooth")
    arm = ReachArm(scene, prior, 0, 0)
    r, q_arm = arm.info, arm.q_key
    c = np.asarray(scene.info.object(task.segments[0].objects[0]).init_pos, float)
    ik = DampedLeastSquaresIK(posture_weight=0.0, restarts=0)
    swing = os.environ.get("SWING") == "1"
    rows = [ln.split("|") for ln in open(table) if ln.strip()[:1].isdigit()]
    print(f"{table}: the reach target moved with each world's peg offset, solved from the prior's arm posture at frame "
          f"{arm.key}; world | offset x, y (mm), yaw (deg) | met (reach_offset) | largest |dq| (rad) | joint | converged | "
          f"within the clip: palm off the target (mm) | (deg) | within both thresholds")
    big = []
    for row in rows:
        w = int(row[0])
        x, y, yaw = (float(v) for v in row[1].split())
        met = int(row[3])
        T = arm.moved_target(c, x, y, yaw)
        sol = ik.solve(arm.robot, [T], q_init=q_arm)
        dq = sol.q[0] - q_arm
        j = int(np.argmax(np.abs(dq)))
        pos_err, rot_err = arm.closest_within_clip(T, swing)
        ok = pos_err < 0.01 and rot_err < 0.26
        big.append((met, float(np.abs(dq).max()), bool(sol.reachable[0]), ok))
        print(f"  {w:3d} | {x:+6.1f} {y:+6.1f} {yaw:+5.1f} | {met} | {np.abs(dq).max():.3f} | {r.joint_names[j]} | "
              f"{bool(sol.reachable[0])} | {1e3 * pos_err:.1f} | {np.degrees(rot_err):.1f} | {int(ok)}")
    big = np.array(big)
    for name, sel in (("met", big[:, 0] == 1), ("not met", big[:, 0] == 0)):
        print(f"  {name}: {int(sel.sum())} worlds, median largest |dq| {np.median(big[sel, 1]):.3f} rad, "
              f"{int((big[sel, 1] > CLIP).sum())} past the {CLIP}-rad clip in the free solve, "
              f"{int(big[sel, 3].sum())} within both thresholds with every joint inside the clip")


if __name__ == "__main__":
    main()
