"""A trained single_one_step policy through EPS randomized episodes: every 5 control steps from the lift
segment on, the peg's height, the palm's distance to its reach target, the palm minus the palm the
prior's joint targets would give, the peg and the number of contacts on the peg (learning_log.md, session 9).

    CKPT=<run>/checkpoints/ckpt_<N>.pt EPS=4 python docs/results/single_arm_cpu_session9/trace_lift.py \
        <processed> single_one_step <scene.pkl> seed=3 [ppo.init_noise_std=0.2]
"""
import os
import sys

import mujoco
import numpy as np
from hydra import compose, initialize_config_dir

from demobot import plugin_loader
from demobot.app import CONF_DIR
from demobot.envs.build import make_env
from demobot.rl.checkpoint import load_checkpoint
from demobot.rl.ppo import PPO
from demobot.rl.trainer import ppo_config


def main(proc, task, scene, *overrides):
    plugin_loader.load_builtin()
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["sim=mujoco", f"+task={task}", f"scene_file={scene}", *overrides])
    env = make_env(cfg, 1, proc)
    ppo = PPO(env.obs_dim, env.nu, ppo_config(cfg), env.device)
    ppo.load_state_dict(load_checkpoint(os.environ["CKPT"])["ppo"])
    m = env.sim.model
    prior_pose = mujoco.MjData(m)
    palm_body = env.sim.info.robots[0].palm_body
    adr = np.asarray(env.sim.info.actuator_qpos_adr)
    peg_body = env.sim.info.object('peg').body
    for ep in range(int(os.environ.get("EPS", 3))):
        td = env.reset()
        print("=== episode", ep)
        for step in range(1, 2000):
            a = ppo.act_inference(td["observation"])
            td["action"] = a
            nxt = env.step(td)["next"]
            seg = int(env.seg[0])
            if seg >= 1 and (step % 5 == 0):
                rd = env.reader.read()
                prior_pose.qpos[:] = env.sim.get("qpos")[0].numpy()
                prior_pose.qpos[adr] = env.demo_action()[0].numpy()
                mujoco.mj_kinematics(m, prior_pose)
                pq = env.subgoals.quantities(rd, env.seg)
                # contacts of the peg with anything but the table
                d = env.sim.datas[0]
                nc = -1
                if d is not None:
                    dd = d
                    nc = sum(1 for c in dd.contact[:dd.ncon] if peg_body in (m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]))
                print(f"t={step*env.dt:.2f} seg {seg} |a|max {float(a.abs().max()):.2f} h {float(pq.height[0,0]):.3f} "
                      f"d_h2o {float(pq.d_h2o[0,0]):.3f} palm-prior {np.round(rd.palm[0,0].numpy()-prior_pose.xpos[palm_body],3)} "
                      f"peg {np.round(rd.pos['peg'][0].numpy(),3)} ncon_peg {nc}")
            if bool(nxt["done"][0]):
                print("done", round(step*env.dt,2), "seg", seg, "truncated" if bool(nxt["truncated"][0]) else "terminated")
                break
            td = nxt.clone()
            if seg >= 2:
                print("lift done at", round(step * env.dt, 2))
                break


if __name__ == "__main__":
    main(*sys.argv[1:])
