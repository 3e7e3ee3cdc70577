"""python docs/results/sync_grasp_session12/lift_contacts.py <processed> [overrides]: every contact on the base in the lift (SQUEEZE rad, default 0.1): body, point in the base frame (mm), normal, force; and the base's tilt."""
import os
import sys

import mujoco
import numpy as np

sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[1] / "sync_grasp_session11"))
from lift_trace import action, make


def contact_rows(m, d, base: int) -> list[str]:
    """Each contact of the base with anything but the table: other body, point in the base frame (mm), normal, force."""
    R, p = d.xmat[base].reshape(3, 3), d.xpos[base]
    rows = []
    for i, c in enumerate(d.contact[:d.ncon]):
        b1, b2 = m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]
        if base in (b1, b2):
            other = b2 if b1 == base else b1
            nm = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, other)
            if nm in ("world", "table") or "table" in nm:
                continue
            f = np.zeros(6)
            mujoco.mj_contactForce(m, d, i, f)
            n = R.T @ c.frame[:3] * (1 if b1 == base else -1)
            rows.append(f"{nm.split('/')[-1]}@{np.round(1e3*(R.T@(c.pos-p))).astype(int).tolist()} n{np.round(n,1).tolist()} {f[0]:.1f}N")
    return rows


def state(m, d, base: int) -> str:
    R = d.xmat[base].reshape(3, 3)
    return f"com_z={1e3*(d.xipos[base][2]-0.75):.0f}mm tilt={np.degrees(np.arccos(np.clip(R[2,2],-1,1))):.0f}deg"


if __name__ == "__main__":
    env, flex = make(sys.argv[1], sys.argv[2:])
    sq = float(os.environ.get("SQUEEZE", "0.1"))
    m, d = env.sim.model, env.sim.datas[0]
    base = [o.body for o in env.sim.info.objects if o.name == "base"][0]
    td = env.reset()
    for step in range(1, 330):
        td["action"] = action(env, flex, sq)
        nxt = env.step(td)["next"]
        t = step * env.dt
        if int(env.seg[0]) >= 1 and step % 6 == 0:
            print(f"t={t:.2f} seg={int(env.seg[0])} {state(m, d, base)}", "; ".join(contact_rows(m, d, base)))
        if bool(nxt["done"][0]):
            print("done", t)
            break
        td = nxt.clone()
