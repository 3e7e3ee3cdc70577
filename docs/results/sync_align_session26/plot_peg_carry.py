"""The peg through sync's align, three ways, over 16 worlds at the demo's poses (the GPU policy's actions
sampled as in training until the align): the policy; its right arm's residual zeroed in align (the arm on the
demo's joints); and that with ``env.hold_squeeze=0.15``. Per control step of each world's own align clock
(goal curriculum at 15 cm): the median over the worlds still in the align then of the peg centre's distance to the right palm (a peg that left
the hand) and to its goal.

    python docs/results/sync_align_session26/plot_peg_carry.py [checkpoint.pt]    # -> peg_carry.png beside this file
"""
import sys
from pathlib import Path

import matplotlib
import torch

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "sync_lift_session15"))
from policy_io import arms_zeroed, gated, load_policy, zero_noise_env  # noqa: E402

ALIGN, RIGHT = 2, 1
VARIANTS = {"the policy": (False, []), "right arm on the prior": (True, []),
            "right arm on the prior, hold_squeeze 0.15": (True, ["env.hold_squeeze=0.15"])}


def trace(ck: str, zero_right: bool, extra: list, n: int = 16) -> tuple[list, list, list]:
    env = zero_noise_env(n, ["+curriculum=reach_rot_threshold", "env.lift_hold_s=0.25", *extra])
    policy = load_policy(env, ck, sample=True)
    act = gated(policy, env, lambda seg: seg == ALIGN, arms_zeroed(env, env.sim.info.robots[RIGHT:RIGHT + zero_right]))
    goal = env.prior.goals["peg"][ALIGN].mean(0)
    t_in, palm_d, goal_d = [], [], []  # per step: the clock and distances of the worlds in align
    torch.manual_seed(0)
    td, alive = env.reset(), torch.ones(n, dtype=torch.bool)
    for _ in range(int(env.prior.duration / env.dt * 3)):
        td["action"] = act(td)
        was = alive & (env.seg == ALIGN)
        nxt = env.step(td)["next"]
        done = nxt["done"].reshape(-1)
        here = was & ~done & (env.seg == ALIGN)
        if here.any():
            r = env.reader.read()
            c = r.kp["peg"].mean(1)
            t_in.append(env.seg_t[here])
            palm_d.append((c - r.palm[:, RIGHT]).norm(dim=1)[here])
            goal_d.append((c - goal).norm(dim=1)[here])
        alive &= ~done
        if not alive.any():
            break
        td = nxt.clone()
    # each world's own clock in the align (they enter it at different times): the median per control step
    # over the worlds still in it then
    k = (torch.cat(t_in) / env.dt).round().long()
    palm, dist = torch.cat(palm_d), torch.cat(goal_d)
    steps = sorted(set(k.tolist()))
    return ([s * env.dt for s in steps], [float(palm[k == s].median()) for s in steps],
            [float(dist[k == s].median()) for s in steps])


def main() -> None:
    ck = sys.argv[1] if len(sys.argv) > 1 else str(HERE.parent / "gpu_session26" / "sync_policy_gpu_7101.pt")
    fig, ax = plt.subplots(1, 2, figsize=(12, 4))
    for name, (zero, extra) in VARIANTS.items():
        t, palm, goal = trace(ck, zero, extra)
        ax[0].plot(t, [1e3 * x for x in palm], label=name)
        ax[1].plot(t, [1e3 * x for x in goal], label=name)
    ax[0].set_title("peg centre to the right palm (mm), median of the worlds in align")
    ax[1].set_title("peg centre to its align goal (mm)")
    ax[1].axhline(150, color="grey", ls="--", lw=0.8)
    for a in ax:
        a.set_xlabel("time in the align segment (s)")
        a.grid(alpha=0.3)
    ax[0].legend()
    fig.tight_layout()
    fig.savefig(HERE / "peg_carry.png", dpi=90)


if __name__ == "__main__":
    main()
