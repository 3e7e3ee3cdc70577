"""How a checkpoint's policy meets sync's reach: W randomized worlds of CPU MuJoCo (actions sampled as in
training, the checkpoint's curricula); at the step each world completes the reach (segment 0 -> 1), the
time, each hand's closest fingertip to its object's surface (mm) and its palm's turn from the demo palm's
orientation at the reach keyframe (deg, world axes: both objects stand at their initial yaw 0 up to the
randomization).

    [W=32] python docs/results/sync_reach_rot_session23/reach_pose.py <checkpoint.pt> [overrides]
    # run S's reach, measured with the position alone as it trained: add env.delta_reach_rot=null
    # the prior alone (zero residual; the checkpoint only sets the curricula): ZERO=1, and at the demo's
    # object poses reset.pos_noise=0 reset.rot_noise=0
"""
import os
import sys
from pathlib import Path
from types import SimpleNamespace

import mujoco
import numpy as np
import torch
from hydra import compose, initialize_config_dir

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "sync_lift_session15"))
from policy_io import load_policy  # noqa: E402

from demobot import plugin_loader  # noqa: E402
from demobot.app import CONF_DIR  # noqa: E402
from demobot.envs.build import make_env  # noqa: E402
from demobot.envs.subgoals import _pose_demo_keyframe  # noqa: E402

PAIRS = {0: "base", 1: "peg"}  # sync: the left hand (robot 0) holds the base, the right the peg


def main() -> None:
    plugin_loader.load_builtin()
    n = int(os.environ.get("W", "32"))
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["+task=sync", "sim=mujoco", "scene_file=.bench/train_sync_scene.pkl",
                                           *sys.argv[2:]])
    env = make_env(cfg, n, ".bench/processed_sync")
    act = load_policy(env, sys.argv[1], sample=True)
    if os.environ.get("ZERO") == "1":
        act = lambda td: torch.zeros(n, env.nu)  # noqa: E731
    d = mujoco.MjData(env.sim.model)
    _pose_demo_keyframe(SimpleNamespace(info=env.sim.info, model=env.sim.model), d, env.prior,
                        int(env.prior.seg_end[0]))
    palms = [r.palm_body for r in env.sim.info.robots]
    demo_q = torch.tensor(np.stack([d.xquat[b] for b in palms]), dtype=torch.float32)
    torch.manual_seed(0)
    td = env.reset()
    rec, alive, prev = {}, torch.ones(n, dtype=torch.bool), env.seg.clone()
    for step in range(1, 400):
        td["action"] = act(td)
        nxt = env.step(td)["next"]
        r = env.reader.read()
        for w in torch.nonzero(alive & (prev == 0) & (env.seg == 1)).flatten().tolist():
            tips = [1e3 * float(torch.cdist(r.tips[w, h], r.surface[o][w]).min()) for h, o in PAIRS.items()]
            q = env.sim.get("xquat")[w, palms].float()
            turn = torch.rad2deg(2 * torch.arccos((q * demo_q).sum(-1).abs().clamp(max=1))).tolist()
            rec[w] = (step * env.dt, *tips, *turn)
        prev = env.seg.clone()
        alive &= ~nxt["done"].reshape(-1)
        if not alive.any():
            break
        td = nxt.clone()
    if not rec:
        print(f"{sys.argv[1]}: none of {n} worlds completed the reach")
        return
    v = torch.tensor(list(rec.values()))
    med = v.median(0).values.tolist()
    print(f"{sys.argv[1]}: {len(rec)} of {n} worlds reach; at that step (medians) time {med[0]:.2f} s, "
          f"fingertip to surface: left/base {med[1]:.0f} mm ({int((v[:, 1] < 20).sum())} under 20), right/peg "
          f"{med[2]:.0f} mm ({int((v[:, 2] < 20).sum())} under 20); palm turn from the demo's: left {med[3]:.0f} deg, "
          f"right {med[4]:.0f} deg")


if __name__ == "__main__":
    main()
