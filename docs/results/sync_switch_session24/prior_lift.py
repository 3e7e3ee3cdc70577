"""The prior alone (zero residual) on sync at the demo's object poses, with the reach met only at the
demo's keyframe time (env.reach_min_phase=1.0, position and turn thresholds loose): every 0.1 s from 3.6 s,
each object's lowest keypoint above the table (mm), the right palm to the peg's and the left palm to the
base's centre (mm) and each hand's summed normal force on its object (N).

    python docs/results/sync_switch_session24/prior_lift.py [overrides]
"""
import sys

import torch
from hydra import compose, initialize_config_dir

from demobot import plugin_loader
from demobot.app import CONF_DIR
from demobot.diagnostics.prior_replay import hand_forces
from demobot.envs.build import make_env


def main() -> None:
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base=None):
        cfg = compose("config", overrides=["+task=sync", "sim=mujoco", "scene_file=.bench/train_sync_scene.pkl",
                                            "reset.pos_noise=0", "reset.rot_noise=0", "env.delta_reach=1.0",
                                            "env.delta_reach_rot=4.0", "env.reach_min_phase=1.0", *sys.argv[1:]])
    plugin_loader.load_builtin()
    env = make_env(cfg, 1, ".bench/processed_sync")
    td = env.reset()
    for step in range(1, 400):
        td["action"] = torch.zeros(1, env.nu)
        nxt = env.step(td)["next"]
        t = step * env.dt
        if step % 5 == 0 and t > 3.5:
            r = env.reader.read()
            low = {o: round(1e3 * float(r.kp[o][0, :, 2].min() - env.subgoals.table_top)) for o in ("base", "peg")}
            print(f"t={t:.2f} segment {int(env.seg[0])} ({float(env.seg_t[0]):.2f} s in): lowest keypoint mm {low}, "
                  f"right palm-peg {1e3 * float((r.palm[0, 1] - r.com['peg'][0]).norm()):.0f}, left palm-base "
                  f"{1e3 * float((r.palm[0, 0] - r.com['base'][0]).norm()):.0f}, N",
                  {k: round(float(v[0]), 1) for k, v in hand_forces(env).items()})
        if bool(nxt["done"][0]):
            print("done at", round(t, 2), "s in segment", int(env.seg[0]))
            break
        td = nxt.clone()


if __name__ == "__main__":
    main()
