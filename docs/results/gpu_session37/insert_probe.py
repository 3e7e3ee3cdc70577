"""What keeps sync's insert from completing, probed at eval time: W worlds from randomized initial object poses
(eval's reset noise), the checkpoint's mean action, the goal threshold at 6.7 mm, one change in the insert per MODE:

    none         as trained
    left0        the left robot's residual zeroed in the insert (arm and hand)
    leftarm0     its arm's residual zeroed          lefthand0  its hand's residual zeroed
    freezehand   the left hand's prior held at 0.2 s into the pre-insert over the pre-insert and the insert
    freezeleft   the same for the whole left robot (arm and hand)
    sq=<rad>     env.hold_squeeze on the right hand's flexion joints in the insert set to <rad> (trained: 0.3)

Per run: how many worlds reached the insert; over each one's insert, the base's lowest height against its goal's
(keypoint centroids, mm) and the closest the peg's centroid came to the goal's height *above the base's* (the
relative depth still missing, mm; negative: below it, a dropped peg); how many got both objects within 6.7 mm of
the insert's goal at one step, and how many the relative depth within 6.7 mm.

    MODE=<mode> [W=32] python docs/results/gpu_session37/insert_probe.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import numpy as np
import torch

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "sync_lift_session15"))
from policy_io import load_ppo, set_delta_goal, sync_env  # noqa: E402

PRE_INSERT, INSERT = 3, 4  # sync: reach, lift, align, pre_insert, insert
DELTA = 0.0067


def residual_mask(env, mode: str) -> torch.Tensor:
    """[nu]: 1, and 0 on the joints MODE zeroes the residual of."""
    left, keep = env.sim.info.robots[0], torch.ones(env.nu)
    ids = list(left.actuator_ids)
    zeroed = {"left0": ids, "leftarm0": ids[:left.n_arm], "lefthand0": ids[left.n_arm:]}.get(mode, [])
    keep[torch.as_tensor(zeroed, dtype=torch.long)] = 0.0
    return keep


def apply_prior_and_squeeze(env, mode: str) -> None:
    left, right, pr = env.sim.info.robots[0], env.sim.info.robots[1], env.prior
    if mode in ("freezehand", "freezeleft"):
        ids = list(left.actuator_ids) if mode == "freezeleft" else list(left.actuator_ids)[left.n_arm:]
        f0, f1 = int(pr.seg_start[PRE_INSERT]), int(pr.seg_end[INSERT])
        pr.q[f0:f1 + 1, ids] = pr.q[f0 + int(0.2 * pr.fps), ids].clone()
    elif mode.startswith("sq="):
        env.squeeze[INSERT, torch.as_tensor(right.flexion_actuators())] = float(mode[3:])


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n, mode = int(os.environ.get("W", "32")), os.environ.get("MODE", "none")
    env = sync_env(n, overrides, os.environ.get("PROCESSED", ".bench/processed_sync_smooth"), noise=True)
    ppo = load_ppo(env, ck)
    set_delta_goal(env, DELTA)
    keep = residual_mask(env, mode)
    apply_prior_and_squeeze(env, mode)
    g = {o: env.subgoals.prior.goals[o][INSERT].cpu().numpy() for o in ("base", "peg")}  # [K, 3]
    low = np.full(n, np.nan)  # the base's lowest centroid height against its goal's in the insert
    short = np.full(n, np.nan)  # the relative depth still missing at its best
    hit = np.zeros(n, bool)
    running = torch.ones(n, dtype=torch.bool)
    td = env.reset()
    for _ in range(int(env.prior.duration / env.dt * 4)):
        a = ppo.act_inference(td["observation"])
        td["action"] = torch.where((env.seg == INSERT).unsqueeze(1), a * keep, a)
        in_insert = (env.seg == INSERT).numpy() & running.numpy()
        nxt = env.step(td)["next"]
        rd = env.reader.read()
        kp = {o: rd.kp[o].cpu().numpy() for o in g}
        c = {o: kp[o].mean(1) for o in g}
        d = {o: np.linalg.norm(kp[o] - g[o], axis=-1).mean(-1) for o in g}
        gc = {o: g[o].mean(0) for o in g}
        rel = (c["peg"][:, 2] - c["base"][:, 2]) - (gc["peg"][2] - gc["base"][2])
        low = np.where(in_insert, np.fmin(low, c["base"][:, 2] - gc["base"][2]), low)
        short = np.where(in_insert, np.fmin(short, rel), short)
        hit |= in_insert & (d["base"] < DELTA) & (d["peg"] < DELTA)
        running &= ~nxt["done"].squeeze(-1)
        if not running.any():
            break
        td = nxt.clone()
    ok = ~np.isnan(low)
    print(f"{mode}: {ok.sum()} of {n} reached the insert; the base's lowest against its goal, median "
          f"{1e3 * np.median(low[ok]):.1f} mm; the relative depth missing at its best, median {1e3 * np.median(short[ok]):.1f} mm "
          f"(least {1e3 * np.min(short[ok]):.1f}); both objects within {1e3 * DELTA:.1f} mm: {hit.sum()}; the relative "
          f"depth within it: {(short[ok] < DELTA).sum()}")


if __name__ == "__main__":
    main()
