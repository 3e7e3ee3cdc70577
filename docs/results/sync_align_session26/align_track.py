"""Why the peg ends low in sync's align: arm tracking or the peg slipping in the hand. Over W worlds (zero
initial-pose noise, the checkpoint's curricula, actions sampled as in training; ZERO_RIGHT=1: the right arm's
residual zeroed in align, so the right arm is commanded the demo's joints there; RIGHT_SCALE=A scales it by A
instead), per world in align, at its first step and at the step the peg came closest to its goal (medians over
worlds); SQUEEZE=RAD adds RAD to the right hand's flexion residual in align:

- the right arm's joint tracking error, max over its joints of |q - a_demo| and of |q - commanded| (rad);
- the peg's centre relative to the right palm (world axes, mm), and how far that moved since the align began:
  a hand that holds the peg keeps it; a peg sliding in the pinch changes it;
- the peg centre's offset from its align goal there (mm).

    [W=16] [ZERO_RIGHT=1 | RIGHT_SCALE=A] python docs/results/sync_align_session26/align_track.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "sync_lift_session15"))
from policy_io import arms_zeroed, gated, load_policy, zero_noise_env  # noqa: E402

ALIGN, RIGHT = 2, 1  # the sync task's align segment; robot 1 holds the peg


def med(x: torch.Tensor) -> list:
    return (1e3 * x.median(0).values).round().tolist()


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n = int(os.environ.get("W", "16"))
    env = zero_noise_env(n, overrides)
    act = load_policy(env, ck, sample=True)
    robot = env.sim.info.robots[RIGHT]
    arm = torch.as_tensor(robot.actuator_ids[:robot.n_arm])
    # RIGHT_SCALE=A: the right arm's residual times A in align (ZERO_RIGHT=1 is A = 0), the path between the
    # policy's arm (1) and the demo's joints (0)
    scale = 0.0 if os.environ.get("ZERO_RIGHT") else float(os.environ.get("RIGHT_SCALE", "1"))
    keep, add = arms_zeroed(env, [robot], scale), torch.zeros(env.nu)
    squeeze = float(os.environ.get("SQUEEZE", "0"))
    if squeeze:  # rad added to the right hand's flexion residual in align (the clip still applies)
        add[torch.as_tensor(robot.flexion_actuators())] = squeeze
    act = gated(act, env, lambda seg: seg == ALIGN, keep, add)
    peg = [o for _, o in env.subgoals.pairs][RIGHT]
    goal = env.prior.goals[peg][ALIGN].mean(0)  # [3]
    rel0 = torch.full((n, 3), float("nan"))
    rel_best, track_demo, track_cmd = torch.zeros(n, 3), torch.zeros(n), torch.zeros(n)
    best, peg_best = torch.full((n,), float("inf")), torch.zeros(n, 3)
    lost = torch.zeros(n, dtype=torch.bool)  # the peg 20 cm or more from the palm at some step in align
    ends = {"completed": 0, "dropped or timed out": 0}
    alive = torch.ones(n, dtype=torch.bool)
    torch.manual_seed(0)
    td = env.reset()
    for _ in range(int(env.prior.duration / env.dt * 3)):
        td["action"] = act(td)
        cmd = env.targets(td["action"])[:, arm]  # the joint targets this step commands (a_demo + clipped residual)
        demo = env.demo_action()[:, arm]  # a_demo of the align at this step (a completion switches it after)
        was = alive & (env.seg == ALIGN)
        nxt = env.step(td)["next"]
        done = nxt["done"].reshape(-1)
        in_align = was & ~done
        ends["completed"] += int((was & (env.seg > ALIGN)).sum())
        ends["dropped or timed out"] += int((was & done).sum())
        if in_align.any():
            r = env.reader.read()
            c = r.kp[peg].mean(1)
            rel = c - r.palm[:, RIGHT]
            lost |= in_align & (rel.norm(dim=1) > 0.2)
            first = in_align & rel0[:, 0].isnan()
            rel0 = torch.where(first.unsqueeze(1), rel, rel0)
            d = (c - goal).norm(dim=1)
            closer = in_align & (d < best)
            best = torch.where(closer, d, best)
            peg_best = torch.where(closer.unsqueeze(1), c - goal, peg_best)
            rel_best = torch.where(closer.unsqueeze(1), rel, rel_best)
            q = r.q[:, arm]
            err_demo = (q - demo).abs().max(1).values
            track_demo = torch.where(closer, err_demo, track_demo)
            track_cmd = torch.where(closer, (q - cmd).abs().max(1).values, track_cmd)
        alive &= ~done
        if not alive.any():
            break
        td = nxt.clone()
    seen = ~rel0[:, 0].isnan()
    print(f"{ck} (right arm's residual x{scale:g} in align): "
          f"{int(seen.sum())} of {n} worlds in align, squeeze {squeeze} rad; align segments {ends}; "
          f"the peg left the hand in {int(lost[seen].sum())}")
    print(f"  peg centre at its closest to the goal, offset (x, y, z) {med(peg_best[seen])} mm, "
          f"distance {1e3 * float(best[seen].median()):.0f} mm median")
    print(f"  peg centre - right palm: align start {med(rel0[seen])} mm, at the closest {med(rel_best[seen])} mm; "
          f"moved {1e3 * float((rel_best - rel0)[seen].norm(dim=1).median()):.0f} mm median")
    print(f"  right arm max |q - a_demo| at the closest {float(track_demo[seen].median()):.3f} rad median"
          f", max |q - commanded| {float(track_cmd[seen].median()):.3f} rad")


if __name__ == "__main__":
    main()
