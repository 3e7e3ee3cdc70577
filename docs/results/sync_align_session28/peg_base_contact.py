"""Does the peg's carry on the prior's path knock the base? W worlds of CPU MuJoCo at the demo's object poses, the
checkpoint's policy (sampled, as in training) until the align; in align the right arm's residual scaled by
RIGHT_SCALE (0: the arm on the demo's joints; 1: the policy's). Per world in align:

- the steps with a contact between the right side (the peg, the right arm and hand) and the left side (the base,
  the left arm and hand), by pair kind: peg-base, peg-left robot, right robot-base, right robot-left robot;
- the base's and the peg's distance to their align goals (mean keypoint distance) at the align's first step, at
  their closest, and at the first cross contact;
- the closest the peg's centre came to the base's centre;
- the reward per step in align, and the return from the align's first step to the episode's end, plain and
  discounted (gamma 0.99, PPO's): what the policy's arm choice trades.

Medians over the worlds (counts: sums and how many worlds had any).

    [W=16] [RIGHT_SCALE=0] python docs/results/sync_align_session28/peg_base_contact.py <checkpoint.pt> [overrides]
"""
import os
import sys
from collections import Counter, defaultdict
from pathlib import Path

import mujoco
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "sync_lift_session15"))
from policy_io import arms_zeroed, gated, load_policy, zero_noise_env  # noqa: E402

ALIGN, RIGHT = 2, 1  # the sync task's align segment; robot 1 (right) holds the peg, robot 0 (left) the base


def body_sides(model) -> dict:
    """body id -> (side, what): 'L'/'R' and 'obj'/'robot' for the two objects and the two robots' bodies."""
    sides = {}
    for b in range(model.nbody):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) or ""
        if name == "base":
            sides[b] = ("L", "base")
        elif name == "peg":
            sides[b] = ("R", "peg")
        elif name.startswith("left/"):
            sides[b] = ("L", "left robot")
        elif name.startswith("right/"):
            sides[b] = ("R", "right robot")
    return sides


def cross_contacts(model, data, sides) -> list:
    """The contact pairs in ``data`` between the left side and the right side, as 'what-what' strings."""
    out = []
    for c in data.contact[:data.ncon]:
        a, b = sides.get(int(model.geom_bodyid[c.geom1])), sides.get(int(model.geom_bodyid[c.geom2]))
        if a and b and a[0] != b[0]:
            r, left = (a, b) if a[0] == "R" else (b, a)
            out.append(f"{r[1]}-{left[1]}")
    return out


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n = int(os.environ.get("W", "16"))
    scale = float(os.environ.get("RIGHT_SCALE", "0"))
    env = zero_noise_env(n, overrides)
    policy = load_policy(env, ck, sample=True)
    act = gated(policy, env, lambda seg: seg == ALIGN, arms_zeroed(env, [env.sim.info.robots[RIGHT]], scale))
    model, datas, sides = env.sim.model, env.sim.datas, body_sides(env.sim.model)
    base_id, peg_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "base"), mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "peg")
    inf = float("inf")
    first, best, at_touch = torch.full((n, 2), inf), torch.full((n, 2), inf), torch.full((n, 2), inf)
    centre = torch.full((n,), inf)
    kinds, worlds_with = Counter(), defaultdict(set)  # per pair kind: world-steps, and the worlds that had it
    in_align = torch.zeros(n, dtype=torch.bool)  # entered the align this episode (the return counts from there)
    ret, disc, k_align, r_align, steps_align = torch.zeros(n), torch.zeros(n), torch.zeros(n), torch.zeros(n), torch.zeros(n)
    subgoals = torch.zeros(n, dtype=torch.long)
    alive = torch.ones(n, dtype=torch.bool)
    torch.manual_seed(0)
    td = env.reset()
    for _ in range(int(env.prior.duration / env.dt * 3)):
        td["action"] = act(td)
        seg = env.seg.clone()
        nxt = env.step(td)["next"]
        done = nxt["done"].reshape(-1)
        r = nxt["reward"].reshape(-1).cpu()
        was_align = alive & (seg == ALIGN)
        in_align |= was_align
        live = alive & in_align
        ret += torch.where(live, r, 0.0)
        disc += torch.where(live, r * 0.99 ** k_align, 0.0)
        k_align += live.float()
        r_align += torch.where(was_align, r, 0.0)
        steps_align += was_align.float()
        subgoals = torch.where(alive & done, env.seg + env.success.long(), subgoals)
        here = alive & ~done & (env.seg == ALIGN)
        if here.any():
            d = env.subgoals.quantities(env.reader.read(), torch.full_like(env.seg, ALIGN)).d_goal  # [n, 2]: base, peg
            for w in torch.nonzero(here).reshape(-1).tolist():
                if first[w, 0] == inf:
                    first[w] = d[w]
                best[w] = torch.minimum(best[w], d[w])
                gap = float(torch.as_tensor(datas[w].xpos[peg_id] - datas[w].xpos[base_id]).norm())
                centre[w] = min(float(centre[w]), gap)
                pairs = cross_contacts(model, datas[w], sides)
                for k in set(pairs):
                    kinds[k] += 1
                    worlds_with[k].add(w)
                if pairs and at_touch[w, 0] == inf:  # the first cross contact
                    at_touch[w] = d[w]
        alive &= ~done
        if not alive.any():
            break
        td = nxt.clone()
    seen = first[:, 0] < inf
    med = lambda x: f"{1e3 * float(x[seen & (x < inf)].median()):.0f}" if (seen & (x < inf)).any() else "-"  # noqa: E731
    print(f"{ck} (right arm's residual x{scale:g} in align), {' '.join(overrides)}: {int(seen.sum())} of {n} worlds in align")
    for k in sorted(kinds):
        print(f"  contact {k}: {kinds[k]} world-steps, in {len(worlds_with[k])} worlds")
    print(f"  worlds with any cross contact: {int((at_touch[:, 0] < inf).sum())}")
    for j, o in enumerate(("base", "peg")):
        print(f"  {o} to its align goal (mm, median): at the align's start {med(first[:, j])}, closest {med(best[:, j])}, "
              f"at the first cross contact {med(at_touch[:, j])}")
    print(f"  peg centre to base centre, closest (mm, median): {med(centre)}")
    a = in_align
    print(f"  align: {float(steps_align[a].mean()):.0f} steps, reward per step {float((r_align[a] / steps_align[a]).mean()):.2f}; "
          f"return from the align's start {float(ret[a].mean()):.0f} (discounted {float(disc[a].mean()):.0f}); "
          f"sub-goals reached {float(subgoals[a].float().mean()):.2f}")


if __name__ == "__main__":
    main()
