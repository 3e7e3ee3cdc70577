"""Six close-ups of the left hand on the base's tab in the lift segment (two views, three moments).

    [SQUEEZE=rad] [CLOSE_S=s] [SCENE=scene.pkl] python docs/results/sync_grasp_session11/render_grasp.py <processed> [overrides]
"""
import os
import sys
from pathlib import Path

import cv2
import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from lift_trace import action, make  # noqa: E402


def main() -> None:
    squeeze, close_s = float(os.environ.get("SQUEEZE", "0")), float(os.environ.get("CLOSE_S", "0"))
    env, flex = make(sys.argv[1], sys.argv[2:], close_s)
    td = env.reset()
    m, d = env.sim.model, env.sim.datas[0]
    renderer = mujoco.Renderer(m, 360, 480)
    base = [o.body for o in env.sim.info.objects if o.name == "base"][0]
    imgs = []
    for step in range(1, 330):
        td["action"] = action(env, flex, squeeze)
        nxt = env.step(td)["next"]
        if int(env.seg[0]) == 1 and len(imgs) < 6 and step % 8 == 0:
            for azimuth in (0, 90):
                cam = mujoco.MjvCamera()
                cam.lookat[:] = d.xpos[base] + np.array([0, 0.12, 0.03])  # the tab, near where the hand holds it
                cam.distance, cam.azimuth, cam.elevation = 0.45, azimuth, -20
                renderer.update_scene(d, cam)
                imgs.append(renderer.render()[:, :, ::-1])
        if bool(nxt["done"][0]):
            break
        td = nxt.clone()
    rows = [np.concatenate(imgs[i:i + 2], 1) for i in range(0, len(imgs), 2)]
    out = Path(__file__).parent / "left_hand_on_tab.png"
    cv2.imwrite(str(out), np.concatenate(rows, 0))
    print(out)


if __name__ == "__main__":
    main()
