"""python docs/results/sync_grasp_session11/peg_contacts.py <processed> [overrides]: which bodies touch the peg (and the base) while the sync prior replays open loop, frames 80-130."""
import collections
import sys

import mujoco
import numpy as np
import torch
from hydra import compose, initialize_config_dir

from demobot import plugin_loader
from demobot.app import CONF_DIR
from demobot.envs.build import make_env

plugin_loader.load_builtin()
proc = sys.argv[1]
with initialize_config_dir(CONF_DIR, version_base="1.3"):
    cfg = compose("config", overrides=["sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0", "curriculum=[]",
                                       "ablation=no_segment", "+task=sync", *sys.argv[2:]])
env = make_env(cfg, 1, proc)
env.reset()
m, d = env.sim.model, env.sim.datas[0]
info = env.sim.info
objs = {o.body: o.name for o in info.objects}
zero = torch.zeros(1, env.nu)
log = collections.defaultdict(lambda: collections.defaultdict(float))
kp0 = {o: k[0].clone() for o, k in env.reader.read().kp.items()}
for _ in range(int(env.prior.duration / env.dt)):
    frame = int(float(env.sim.get("time")[0]) * env.prior.fps)
    if frame > 135:
        break
    target, qd = env.targets_and_velocity(zero)
    env.sim.step(env.cfg.decimation, env.c.actuator.control(target, qd))
    c6 = np.zeros(6)
    for i, c in enumerate(d.contact[:d.ncon]):
        b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
        for ob, other in ((b1, b2), (b2, b1)):
            if ob in objs:
                mujoco.mj_contactForce(m, d, i, c6)
                log[frame // 5][f"{objs[ob]}<-{mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, other)}"] = max(
                    log[frame // 5][f"{objs[ob]}<-{mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, other)}"], c6[0])
    rd = env.reader.read()
    if frame % 5 == 0:
        mv = {o: round(1e3 * float((rd.kp[o][0] - kp0[o]).norm(dim=-1).max())) for o in kp0}
        log[frame // 5]["_moved_mm"] = str(mv)
for b in sorted(log):
    if 16 <= b <= 27:
        print(f"frames {5*b}-{5*b+4}:", {k: (round(v, 1) if isinstance(v, float) else v) for k, v in log[b].items() if k != "peg<-world" and not k.endswith("<-table")})
