"""A trained policy, one randomized episode: every 10 control steps from the carry segment on, the palm, the
palm the prior's joint targets would give, the peg and d_goal (learning_log.md, session 8).

Session 7's checkpoint has the old observation, so run it on that code (a worktree of 4342b18):

    git worktree add /tmp/wt7 4342b18 && cd /tmp/wt7
    CKPT=<session 7 run>/checkpoints/ckpt_002577.pt PYTHONPATH=/tmp/wt7 python \\
        /path/to/docs/results/single_arm_cpu_session8/trace_align.py <processed> single_one_step <scene.pkl> seed=1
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
    prior_pose = mujoco.MjData(m)  # the robot at the prior's joint targets, objects where they are
    palm_body = env.sim.info.robots[0].palm_body
    adr = np.asarray(env.sim.info.actuator_qpos_adr)
    td = env.reset()
    for step in range(1, 2000):
        a = ppo.act_inference(td["observation"])
        td["action"] = a
        nxt = env.step(td)["next"]
        seg = int(env.seg[0])
        if seg >= 2 and step % 10 == 0:
            rd = env.reader.read()
            prior_pose.qpos[:] = env.sim.get("qpos")[0].numpy()
            prior_pose.qpos[adr] = env.demo_action()[0].numpy()
            mujoco.mj_kinematics(m, prior_pose)
            pq = env.subgoals.quantities(rd, env.seg)
            print(f"t={step * env.dt:.2f} seg {seg} clock {float(env._clock()[0]):.2f} "
                  f"|policy mean|max {float(a.abs().max()):.2f} palm {np.round(rd.palm[0, 0].numpy(), 3)} "
                  f"prior palm {np.round(prior_pose.xpos[palm_body], 3)} peg {np.round(rd.pos['peg'][0].numpy(), 3)} "
                  f"d_goal {float(pq.d_goal[0, 0]):.3f}")
        if bool(nxt["done"][0]):
            print("done", step * env.dt, "truncated" if bool(nxt["truncated"][0]) else "terminated")
            break
        td = nxt.clone()


if __name__ == "__main__":
    main(*sys.argv[1:])
