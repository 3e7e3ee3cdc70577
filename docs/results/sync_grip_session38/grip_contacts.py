"""How the left hand holds sync's base in the insert: one world from the demo's object poses, the checkpoint's mean
action, the goal threshold at 6.7 mm. At the insert's first step and every 0.2 s of its first second: each contact
on the base, by the body it touches, at which point of the base (its frame, mm, from the base's centre of mass),
with its normal (the base's frame, pointing into the base) and its normal and friction force (N); then the sum of
the hand's forces and their torque about the base's centre of mass (world, N and N m) beside the base's weight.
Whether the fingers pinch the base across it (normals opposed) or it rests on them, and which link carries it.

    python docs/results/sync_grip_session38/grip_contacts.py <checkpoint.pt> [overrides]
"""
import sys
from pathlib import Path

import mujoco
import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "sync_lift_session15"))
sys.path.insert(0, str(HERE.parent / "gpu_session32"))
from insert import INSERT  # noqa: E402
from policy_io import first_episodes, load_ppo, set_delta_goal, zero_noise_env  # noqa: E402


def contacts_on(m, d, body: int) -> list[tuple]:
    """(other body's name, world point, world normal into ``body``, normal N, friction N, world force on ``body``)
    per contact on ``body``."""
    f6, out = np.zeros(6), []
    for i, c in enumerate(d.contact[:d.ncon]):
        b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
        if body not in (b1, b2):
            continue
        mujoco.mj_contactForce(m, d, i, f6)  # in the contact's frame: normal first, from geom1 to geom2
        sign = 1.0 if b2 == body else -1.0
        out.append((mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b1 if b2 == body else b2), c.pos.copy(),
                    sign * c.frame[:3], float(f6[0]), float(np.linalg.norm(f6[1:3])),
                    sign * c.frame.reshape(3, 3).T @ f6[:3]))
    return out


def show(m, d, base: int, t: float) -> None:
    rot, com = d.xmat[base].reshape(3, 3), d.xipos[base]
    force, torque = np.zeros(3), np.zeros(3)
    print(f"  t = {t:.2f} s into the insert")
    for name, pos, normal, fn, ft, f in sorted(contacts_on(m, d, base), key=lambda c: c[0]):
        p, n = 1e3 * rot.T @ (pos - com), rot.T @ normal
        force, torque = force + f, torque + np.cross(pos - com, f)
        print(f"    {name:24s} at ({p[0]:6.1f}, {p[1]:6.1f}, {p[2]:6.1f}) mm  normal ({n[0]:5.2f}, {n[1]:5.2f}, {n[2]:5.2f})"
              f"  {fn:5.2f} N normal, {ft:5.2f} N friction")
    print(f"    sum ({force[0]:5.2f}, {force[1]:5.2f}, {force[2]:5.2f}) N, torque about the com ({torque[0]:6.3f}, "
          f"{torque[1]:6.3f}, {torque[2]:6.3f}) N m; weight {m.body_mass[base] * 9.81:.2f} N")


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    env = zero_noise_env(1, overrides, ".bench/processed_sync_smooth")
    ppo = load_ppo(env, ck)
    set_delta_goal(env, 0.0067)
    m, d, base = env.sim.model, env.sim.datas[0], env.sim.info.object("base").body
    print(f"{ck}: one world, the mean, {' '.join(overrides)}; the base's frame: x, y, z of its body")
    k = 0  # control steps into the insert
    for seg, _, _, _ in first_episodes(env, lambda td: ppo.act_inference(td["observation"])):
        if int(seg[0]) == INSERT:
            if k % 10 == 0:
                show(m, d, base, k * env.dt)
            k += 1
        if k * env.dt > 1.0:
            return


if __name__ == "__main__":
    main()
