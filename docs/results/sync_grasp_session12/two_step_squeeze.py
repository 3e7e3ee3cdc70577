"""A residual that changes once in time: can the left hand hold the post base if it squeezes 0.1 rad while
the base comes up and then tightens (the constant squeezes of squeeze_grid.py lift it but none holds it)?

    SCENE=.bench/train_sync_scene.pkl python docs/results/sync_grasp_session12/two_step_squeeze.py <processed> [overrides]

From the lift segment on: every left flexion joint at FIRST rad for T seconds, then at SECOND (right hand
0.1 throughout). Prints the base's largest lift, the last segment reached and its time 30 mm up.
"""
import itertools
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sync_grasp_session11"))
from lift_trace import make  # noqa: E402


def run(processed, overrides, first: float, t_switch: float, second: float) -> dict:
    env, flex = make(processed, overrides)
    names = env.sim.info.actuator_joint_names()
    left = torch.as_tensor([names[i].startswith("left/") for i in flex])
    flex = torch.as_tensor(flex)
    td = env.reset()
    z0 = float(env.reader.read().kp["base"][0, :, 2].min())
    best, last, air, t_lift = 0.0, 0, 0.0, None
    for step in range(900):
        a = torch.zeros(env.n, env.nu)
        if int(env.seg[0]) >= 1:
            t_lift = step * env.dt if t_lift is None else t_lift
            late = step * env.dt - t_lift >= t_switch
            a[:, flex] = torch.where(left, torch.tensor(second if late else first), torch.tensor(0.1))
        td["action"] = a
        nxt = env.step(td)["next"]
        dz = float(env.reader.read().kp["base"][0, :, 2].min()) - z0
        if abs(dz) < 1.0:  # (a simulation that blew up reads metres)
            best, air = max(best, dz), air + env.dt * (dz >= 0.03)
        last = max(last, int(env.seg[0]))
        if bool(nxt["done"][0]):
            break
        td = nxt.clone()
    return {"base_lift_mm": round(1e3 * best), "last_segment": last, "base_in_air_s": round(air, 2),
            "success": bool(env.success[0])}


def main() -> None:
    processed, overrides = sys.argv[1], sys.argv[2:]
    for t_switch, second in itertools.product((0.3, 0.5, 0.7), (0.15, 0.2, 0.25)):
        print(f"first=0.1 switch_s={t_switch} second={second}", run(processed, overrides, 0.1, t_switch, second),
              flush=True)


if __name__ == "__main__":
    main()
