"""The sync training env (segments, curricula, zero residual), world 0: what happens after the reach.

    [SQUEEZE=rad] [CLOSE_S=s] [SCENE=scene.pkl] python docs/results/sync_grasp_session11/lift_trace.py <processed> [overrides]

HAND_GRIP_SCALE scales the hands' PD gain and torque limit (a what-if). OBJECT_FRICTION="slide,torsion" sets the
objects' colliders' sliding and torsional friction (a what-if; MuJoCo takes the larger of the two geoms'). BASE_MASS_SCALE scales the base's mass and inertia (a what-if). SQUEEZE adds that residual to every flexion joint of both hands from the lift segment on; CLOSE_S holds the
arms at the lift's first frame for that long while the fingers blend from the pre-grasp's open pose to the
demo's (then the segment plays from its start). Prints, every other control step of the lift: each object's
largest keypoint displacement and its lowest keypoint's height change (mm), and each hand's summed normal
and net vertical force on its object (N).
"""
import os
import sys

import torch
from hydra import compose, initialize_config_dir

from demobot import plugin_loader
from demobot.app import CONF_DIR
from demobot.diagnostics.prior_replay import hand_forces
from demobot.envs.build import make_env
from demobot.scene.info import is_collider


def make(processed: str, overrides: list[str], close_s: float = 0.0):
    """(env, flexion actuator ids): one world of CPU MuJoCo, no initial-pose noise, as training runs it."""
    plugin_loader.load_builtin()
    scene = [f"scene_file={os.environ['SCENE']}"] if os.environ.get("SCENE") else []
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0", "+task=sync",
                                           *scene, *overrides])
    env = make_env(cfg, 1, processed)
    names = env.sim.info.actuator_joint_names()
    # the hands' flexion actuators (RobotInfo.flexion_actuators since session 26; before, a name list here)
    flex = sorted(int(i) for r in env.sim.info.robots for i in r.flexion_actuators())
    if close_s > 0:
        dwell(env, close_s)
    scale = float(os.environ.get("BASE_MASS_SCALE", "1"))  # a what-if only: is the grip too weak, or wrong?
    if scale != 1.0:
        b = [o.body for o in env.sim.info.objects if o.name == "base"][0]
        env.sim.model.body_mass[b] *= scale
        env.sim.model.body_inertia[b] *= scale
    if os.environ.get("OBJECT_FRICTION"):  # a what-if only: does a stickier contact hold the base?
        slide, torsion = (float(v) for v in os.environ["OBJECT_FRICTION"].split(","))
        m, bodies = env.sim.model, {o.body for o in env.sim.info.objects}
        ids = [g for g in range(m.ngeom) if m.geom_bodyid[g] in bodies and is_collider(m, g)]
        m.geom_friction[ids, 0], m.geom_friction[ids, 1] = slide, torsion
    grip = float(os.environ.get("HAND_GRIP_SCALE", "1"))  # a what-if only: the hands' kp and torque limit
    if grip != 1.0:
        act = env.c.actuator
        hand = torch.as_tensor([i for i, n in enumerate(names) if "/joint_" in n])
        act.kp[hand] *= grip
        act.effort[hand] *= grip
    return env, flex


def dwell(env, close_s: float) -> None:
    """The lift segment (1) starts with close_s of the arms held while the fingers close (patched in)."""
    targets, clock = env.targets_and_velocity, env._clock
    hand = torch.cat([torch.as_tensor(d) for d in env.hand_dims])

    def blended(residual):
        target, qd = targets(residual)
        if int(env.seg[0]) == 1:
            w = min(1.0, float(env.seg_t[0]) / close_s)
            target = target.clone()
            target[:, hand] = env.open_pose[hand] + w * (target[:, hand] - env.open_pose[hand])
            if qd is not None and w < 1.0:
                qd = qd.clone()
                qd[:, hand] = 0.0
        return target, qd

    env.targets_and_velocity = blended
    env._clock = lambda: torch.where(env.seg == 1, (env.seg_t - close_s).clamp(min=0.0), clock())


def action(env, flex, squeeze: float) -> torch.Tensor:
    a = torch.zeros(env.n, env.nu)
    if int(env.seg[0]) >= 1:
        a[:, flex] = squeeze
    return a


def main() -> None:
    squeeze, close_s = float(os.environ.get("SQUEEZE", "0")), float(os.environ.get("CLOSE_S", "0"))
    env, flex = make(sys.argv[1], sys.argv[2:], close_s)
    td = env.reset()
    kp0 = {o: k[0].clone() for o, k in env.reader.read().kp.items()}
    z0 = {o: float(k[:, 2].min()) for o, k in kp0.items()}
    for step in range(1, 400):
        td["action"] = action(env, flex, squeeze)
        nxt = env.step(td)["next"]
        rd = env.reader.read()
        if int(env.seg[0]) >= 1 and step % 2 == 0:
            mv = {o: round(1e3 * float((rd.kp[o][0] - kp0[o]).norm(dim=-1).max())) for o in kp0}
            dz = {o: round(1e3 * (float(rd.kp[o][0, :, 2].min()) - z0[o])) for o in kp0}
            f = {k: (round(float(v[0]), 1), round(float(v[1]), 1)) for k, v in hand_forces(env).items()}
            print(f"t={step * env.dt:.2f} seg={int(env.seg[0])} moved_mm={mv} dz_mm={dz} hand_N={f}")
        if bool(nxt["done"][0]):
            print("done at", round(step * env.dt, 2), "terminated", bool(nxt["terminated"][0]),
                  "success", bool(env.success[0]))
            break
        td = nxt.clone()


if __name__ == "__main__":
    main()
