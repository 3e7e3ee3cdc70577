"""Which of mujoco_warp's overflow bits the env's fault check sees, per segment, with a trained policy on
Warp's CPU kernels (learning_log.md, session 9: "A solver at its iteration limit was a fault").

    CKPT=<run>/checkpoints/ckpt_001580.pt N=16 STEPS=600 python docs/results/single_arm_cpu_session9/overflow_bits.py \\
        <processed> single_one_step <scene.pkl>

Run on ffd6da2's parent (a worktree) for the count before the fix, on ffd6da2 for after: the env's own fault
count is printed last. Bits: NEFC 1, NARROWPHASE 8, ITERATIONS 512, LS_ITERATIONS 1024.
"""
import os
import sys

from hydra import compose, initialize_config_dir

from demobot import plugin_loader
from demobot.app import CONF_DIR
from demobot.envs.build import make_env
from demobot.rl.checkpoint import load_checkpoint
from demobot.rl.ppo import PPO
from demobot.rl.trainer import ppo_config


def main(proc, task, scene):
    plugin_loader.load_builtin()
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["sim=mujoco_warp", "device=cpu", f"+task={task}", f"scene_file={scene}"])
    n, steps = int(os.environ.get("N", 16)), int(os.environ.get("STEPS", 400))
    env = make_env(cfg, n, proc)
    ppo = PPO(env.obs_dim, env.nu, ppo_config(cfg), env.device)
    ppo.load_state_dict(load_checkpoint(os.environ["CKPT"])["ppo"])
    seen = {}
    check = env.sim.overflow

    def spy():  # the word as the env's fault check reads it, before any reset of this step clears it
        seen["word"] = env.sim._overflow.clone()
        return check()

    env.sim.overflow = spy
    td = env.reset()
    bits, total = {}, {}
    for _ in range(steps):
        td["action"] = ppo.act_inference(td["observation"])
        seg = env.seg.clone()
        _, td = env.step_and_maybe_reset(td)
        for i in range(n):
            s = int(seg[i])
            total[s] = total.get(s, 0) + 1
            if int(seen["word"][i]):
                per = bits.setdefault(s, {})
                per[int(seen["word"][i])] = per.get(int(seen["word"][i]), 0) + 1
    print("world-steps per segment", total)
    print("overflow words seen (segment: {word: world-steps})", bits)
    print("worlds reset as faulted by the env:", int(env.stats.faults))


if __name__ == "__main__":
    main(*sys.argv[1:4])
