"""Where the left hand touches the post base under session 12's best open-loop residual (0.1 rad for the
lift's first 0.3 s, then 0.15): every contact on the base (body, point in the base frame in mm, normal,
force) and its tilt, every 6th control step from the lift on, to the end of the episode.

    SCENE=.bench/train_sync_scene.pkl python docs/results/sync_hold_session13/pinch_contacts.py <processed> [overrides]
"""
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sync_grasp_session12"))
from lift_contacts import contact_rows, state  # noqa: E402
from play import make  # noqa: E402


def main() -> None:
    env, flex = make(sys.argv[1], sys.argv[2:])
    names = env.sim.info.actuator_joint_names()
    left = torch.as_tensor([names[i].startswith("left/") for i in flex])
    flex = torch.as_tensor(flex)
    m, d = env.sim.model, env.sim.datas[0]
    base = [o.body for o in env.sim.info.objects if o.name == "base"][0]
    td, t_lift = env.reset(), None
    for step in range(1, 900):
        a = torch.zeros(env.n, env.nu)
        if int(env.seg[0]) >= 1:
            t_lift = step * env.dt if t_lift is None else t_lift
            late = step * env.dt - t_lift >= 0.3
            a[:, flex] = torch.where(left, torch.tensor(0.15 if late else 0.1), torch.tensor(0.1))
        td["action"] = a
        nxt = env.step(td)["next"]
        if t_lift is not None and step % 6 == 0:
            print(f"t={step * env.dt:.2f} seg={int(env.seg[0])} {state(m, d, base)}", "; ".join(contact_rows(m, d, base)))
        if bool(nxt["done"][0]):
            print("done", round(step * env.dt, 2), "success", bool(env.success[0]))
            break
        td = nxt.clone()


if __name__ == "__main__":
    main()
