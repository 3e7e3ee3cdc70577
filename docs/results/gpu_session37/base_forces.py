"""The forces on sync's base in the insert: one world from the demo's object poses, the checkpoint's mean action,
the goal threshold at 6.7 mm. Every 5 control steps of the insert's first 1.5 s, the summed contact force on the
base from the peg and from everything else (the left hand), in world axes (N), beside the base's weight: whether
the peg in the hole drags the base down in its hand.

    python docs/results/gpu_session37/base_forces.py <checkpoint.pt> [overrides]
"""
import sys
from pathlib import Path

import mujoco
import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "sync_lift_session15"))
sys.path.insert(0, str(HERE.parent / "sync_drift_session31"))
sys.path.insert(0, str(HERE.parent / "gpu_session32"))
from insert import INSERT  # noqa: E402
from policy_io import load_ppo, set_delta_goal, zero_noise_env  # noqa: E402


def forces_on(m, d, body: int, partner: int) -> tuple[np.ndarray, np.ndarray]:
    """([3] from ``partner``, [3] from everything else) world N: the contact forces on ``body``."""
    f6, parts = np.zeros(6), [np.zeros(3), np.zeros(3)]
    for i, c in enumerate(d.contact[:d.ncon]):
        b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
        if body not in (b1, b2):
            continue
        mujoco.mj_contactForce(m, d, i, f6)
        on_geom2 = c.frame.reshape(3, 3).T @ f6[:3]  # the force geom1 exerts on geom2, world axes
        parts[int((b1 if b2 == body else b2) != partner)] += on_geom2 if b2 == body else -on_geom2
    return parts[0], parts[1]


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    env = zero_noise_env(1, overrides, ".bench/processed_sync_smooth")
    ppo = load_ppo(env, ck)
    set_delta_goal(env, 0.0067)
    m, d = env.sim.model, env.sim.datas[0]
    base, peg = env.sim.info.object("base").body, env.sim.info.object("peg").body
    print(f"{ck}: one world, the mean, {' '.join(overrides)}; the base's weight {m.body_mass[base] * 9.81:.2f} N")
    print("  t in the insert (s) | on the base from the peg (x, y, z) N | from everything else")
    td, k = env.reset(), 0
    for _ in range(int(env.prior.duration / env.dt * 4)):
        td["action"] = ppo.act_inference(td["observation"])
        seg = int(env.seg[0])
        nxt = env.step(td)["next"]
        if seg == INSERT:
            k += 1
            if k % 5 == 0:
                from_peg, rest = forces_on(m, d, base, peg)
                print(f"  {k * env.dt:4.2f} | {np.array2string(from_peg, precision=2)} | {np.array2string(rest, precision=2)}")
        if bool(nxt["done"][0]) or k * env.dt >= 1.5:
            return
        td = nxt.clone()


if __name__ == "__main__":
    main()
