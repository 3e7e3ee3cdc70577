"""A checkpoint's policy in the zero-noise sync env, world 0: every 5th control step of the lift, each object's
lowest-keypoint rise (mm), each hand's summed normal and net vertical force on its object (N), the left
fingers' residual; CONTACTS=1 adds every contact on the base (body, point in the base frame in mm, normal, N).

    [SAMPLE=1 SEED=s] [CONTACTS=1] python docs/results/sync_lift_session15/policy_contacts.py <checkpoint.pt>
"""
import os
import sys
from pathlib import Path

import torch

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "sync_grasp_session11"))
sys.path.insert(0, str(HERE.parent / "sync_grasp_session12"))
from lift_contacts import contact_rows, state  # noqa: E402
from lift_trace import make  # noqa: E402
from policy_io import load_policy  # noqa: E402

from demobot.diagnostics.prior_replay import hand_forces  # noqa: E402


def main() -> None:
    env, flex = make(".bench/processed_sync", ["scene_file=.bench/train_sync_scene.pkl", *sys.argv[2:]])
    act = load_policy(env, sys.argv[1], sample=os.environ.get("SAMPLE") == "1")
    torch.manual_seed(int(os.environ.get("SEED", "0")))
    m, d = env.sim.model, env.sim.datas[0]
    base = [o.body for o in env.sim.info.objects if o.name == "base"][0]
    td = env.reset()
    z0 = {o: float(k[0, :, 2].min()) for o, k in env.reader.read().kp.items()}
    for step in range(1, 600):
        td["action"] = act(td)
        nxt = env.step(td)["next"]
        if int(env.seg[0]) >= 1 and step % 5 == 0:
            kp = env.reader.read().kp
            dz = {o: round(1e3 * (float(kp[o][0, :, 2].min()) - z0[o])) for o in kp}
            f = {k: (round(float(v[0]), 1), round(float(v[1]), 1)) for k, v in hand_forces(env).items()}
            fl = td["action"][0, flex]
            if os.environ.get("CONTACTS"):
                print("   ", state(m, d, base), "; ".join(contact_rows(m, d, base)))
            print(f"t={step * env.dt:.2f} seg={int(env.seg[0])} dz_mm={dz} hand_N={f} "
                  f"left_flex_residual mean {float(fl.mean()):.3f} min {float(fl.min()):.2f} max {float(fl.max()):.2f}")
        if bool(nxt["done"][0]):
            print("done", round(step * env.dt, 2), "terminated", bool(nxt["terminated"][0]), "segment", int(env.seg[0]))
            break
        td = nxt.clone()


if __name__ == "__main__":
    main()
