"""World 0 of sync's align, step by step, with the right arm's residual zeroed there (the arm on the demo's
joints): the right palm against the demo's hand base at the same demo frame, the peg's centre against its goal,
and the arm's tracking error, every 10 control steps (0.2 s) until the episode ends.

    python docs/results/sync_align_session26/trace_world0.py [checkpoint.pt] [overrides]
"""
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "sync_lift_session15"))
from policy_io import arms_zeroed, gated, load_policy, zero_noise_env  # noqa: E402

ALIGN, RIGHT = 2, 1


def main() -> None:
    ck = sys.argv[1] if len(sys.argv) > 1 else "docs/results/gpu_session26/sync_policy_gpu_7101.pt"
    env = zero_noise_env(4, ["+curriculum=reach_rot_threshold", "env.lift_hold_s=0.25", *sys.argv[2:]])
    policy = load_policy(env, ck, sample=True)
    robot = env.sim.info.robots[RIGHT]
    arm = torch.as_tensor(robot.actuator_ids[:robot.n_arm])
    act = gated(policy, env, lambda seg: seg == ALIGN, arms_zeroed(env, [robot]))
    hand_base = np.load(".bench/processed_sync/processed.npz")["hand_base_right"][:, :3, 3]
    start, last, fps = int(env.prior.seg_start[ALIGN]), int(env.prior.seg_end[ALIGN]), env.prior.fps
    goal = env.prior.goals["peg"][ALIGN].mean(0)
    torch.manual_seed(0)
    td = env.reset()
    for i in range(int(env.prior.duration / env.dt * 3)):
        td["action"] = act(td)
        nxt = env.step(td)["next"]
        if int(env.seg[0]) == ALIGN and i % 10 == 0:
            r = env.reader.read()
            t = float(env.seg_t[0])
            f = min(start + int(t * fps), last)
            err = float((r.q[0, arm] - env.demo_action()[0, arm]).abs().max())
            print(f"t={t:.2f} s frame {f}: palm {r.palm[0, RIGHT].numpy().round(3)}, demo hand base "
                  f"{hand_base[f].round(3)}; peg {r.kp['peg'][0].mean(0).numpy().round(3)}, goal "
                  f"{goal.numpy().round(3)}; arm max |q - a_demo| {err:.3f} rad")
        if bool(nxt["done"].reshape(-1)[0]):
            break
        td = nxt.clone()


if __name__ == "__main__":
    main()
