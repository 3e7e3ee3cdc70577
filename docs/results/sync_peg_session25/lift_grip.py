"""What each hand does in sync's lift segment, over W worlds (zero initial-pose noise, the checkpoint's
curricula, actions sampled as in training; MEAN=1: the mean; ZERO=1: the prior alone; ZERO_HAND=0 or 1: the
policy with that robot's residual zeroed from the switch on, its arm and hand on the prior alone in the lift;
ZERO_PART=arm or fingers: of
that robot only the arm's or the hand's joints; MEAN_HAND=0 or 1: that robot's residual the policy's mean from the switch on, without the sampling noise). Per hand, over the
worlds that reached the lift (medians, and how many): its palm's distance to its object's centre at the switch
and 0.3 s after it (mm), its closest fingertip to the object's surface 0.3 s after (mm), the largest summed
normal force it put on the object in the lift (N), how many worlds touched the object at all, and the object's
highest rise (mm); and how many worlds completed the lift. A hand that is at its object at the switch and then leaves it shows as a larger palm
distance after than at the switch.

    [W=16] [MEAN=1|ZERO=1|ZERO_HAND=1 [ZERO_PART=arm]|MEAN_HAND=1] python docs/results/sync_peg_session25/lift_grip.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "sync_lift_session15"))
from policy_io import load_policy, zero_noise_env  # noqa: E402

from demobot.diagnostics.prior_replay import hand_forces  # noqa: E402

LIFT, AFTER_S = 1, 0.3  # the sync task's lift segment; when after the switch the hand is measured
PAIRS = {0: "base", 1: "peg"}  # the left hand (robot 0) holds the base, the right the peg


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n = int(os.environ.get("W", "16"))
    env = zero_noise_env(n, overrides)
    act = load_policy(env, ck, sample=os.environ.get("MEAN") != "1")
    if os.environ.get("ZERO") == "1":
        act = lambda td: torch.zeros(n, env.nu)  # noqa: E731
    robots = [r.name for r in env.sim.info.robots]
    if os.environ.get("MEAN_HAND"):
        mine = torch.zeros(env.nu, dtype=torch.bool)
        mine[torch.as_tensor(env.sim.info.robots[int(os.environ["MEAN_HAND"])].actuator_ids)] = True
        sampled, mean = act, load_policy(env, ck, sample=False)
        act = lambda td: torch.where(mine & (env.seg >= LIFT).unsqueeze(1), mean(td), sampled(td))  # noqa: E731
    if os.environ.get("ZERO_HAND"):
        keep, robot = torch.ones(env.nu), env.sim.info.robots[int(os.environ["ZERO_HAND"])]
        ids = {"arm": robot.actuator_ids[:robot.n_arm], "fingers": robot.actuator_ids[robot.n_arm:]}
        keep[torch.as_tensor(ids.get(os.environ.get("ZERO_PART"), robot.actuator_ids))] = 0.0
        policy = act
        act = lambda td: policy(td) * torch.where((env.seg >= LIFT).unsqueeze(1), keep, 1.0)  # noqa: E731
    torch.manual_seed(0)
    td = env.reset()
    r = env.reader.read()
    z0 = {o: r.kp[o][..., 2].amin(-1) for o in PAIRS.values()}
    nan = lambda: torch.full((n, len(PAIRS)), float("nan"))  # noqa: E731
    at_switch, after, tip_after = nan(), nan(), nan()
    force, rise = torch.zeros(n, len(PAIRS)), torch.full((n, len(PAIRS)), -1.0)
    t_lift, alive, passed = torch.full((n,), -1.0), torch.ones(n, dtype=torch.bool), torch.zeros(n, dtype=torch.bool)
    for step in range(int(env.prior.duration / env.dt * 3)):
        td["action"] = act(td)
        nxt = env.step(td)["next"]
        r = env.reader.read()
        in_lift = alive & (env.seg == LIFT)
        passed |= alive & (env.seg > LIFT)
        t_lift = torch.where(in_lift & (t_lift < 0), torch.zeros(()), torch.where(in_lift, t_lift + env.dt, t_lift))
        for h, o in PAIRS.items():
            palm = (r.palm[:, h] - r.com[o]).norm(dim=-1)
            first = in_lift & torch.isnan(at_switch[:, h])
            at_switch[first, h] = palm[first]
            late = in_lift & torch.isnan(after[:, h]) & (t_lift >= AFTER_S - 1e-6)
            after[late, h] = palm[late]
            tip = torch.cdist(r.tips[:, h], r.surface[o]).amin((-1, -2))
            tip_after[late, h] = tip[late]
            rise[in_lift, h] = torch.maximum(rise[in_lift, h], (r.kp[o][..., 2].amin(-1) - z0[o])[in_lift])
        for w in torch.nonzero(in_lift).flatten().tolist():
            f = hand_forces(env, w)
            for h, o in PAIRS.items():
                force[w, h] = max(float(force[w, h]), f[f"{robots[h]}/{o}"][0])
        alive &= ~nxt["done"].reshape(-1)
        if not alive.any():
            break
        td = nxt.clone()
    seen = ~torch.isnan(at_switch[:, 0])
    print(f"{ck}: {int(seen.sum())} of {n} worlds reached the lift, {int(passed.sum())} completed it")
    med = lambda v: float(v[~torch.isnan(v)].median()) if (~torch.isnan(v)).any() else float("nan")  # noqa: E731
    for h, o in PAIRS.items():
        s = seen
        print(f"  {robots[h]} hand / {o}: palm to centre at the switch {1e3 * med(at_switch[s, h]):.0f} mm, "
              f"{AFTER_S} s after {1e3 * med(after[s, h]):.0f} mm (farther in {int((after[s, h] > at_switch[s, h] + 0.02).sum())}); "
              f"closest tip then {1e3 * med(tip_after[s, h]):.0f} mm; peak force {med(force[s, h]):.1f} N, "
              f"touched in {int((force[s, h] > 0.5).sum())}; rise {1e3 * med(rise[s, h]):.0f} mm (>50 mm in {int((rise[s, h] > 0.05).sum())})")


if __name__ == "__main__":
    main()
