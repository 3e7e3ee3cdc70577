"""What keeps sync's insert from completing, probed at eval time: W worlds from randomized initial object poses
(eval's reset noise), the checkpoint's mean action, the goal threshold at 6.7 mm, one change in the insert per MODE:

    none         as trained
    left0        the left robot's residual zeroed in the insert (arm and hand)
    leftarm0     its arm's residual zeroed          lefthand0  its hand's residual zeroed
    freezehand   the left hand's prior held at 0.2 s into the pre-insert over the pre-insert and the insert
    freezeleft   the same for the whole left robot (arm and hand)
    sq=<rad>     env.hold_squeeze on the right hand's flexion joints in the insert set to <rad> (trained: 0.3)
    sqL=<rad>    the same on the left hand's (the base's)
    holdhand     the left hand's joint targets held, through the insert, where they were as it began
    holdleft     the same for the whole left robot (arm and hand)

Per run: how many worlds reached the insert; over each one's insert, the base's lowest height against its goal's
(keypoint centroids, mm) and the deepest the peg's lower end got into the hole in the base's own frame
(insert.py's measure: below the top face, within HOLE_R of the axis; the insert's goal has it 39.2 mm in); how many
got both objects within 6.7 mm of the insert's goal at one step, and how many the end within 6.7 mm of the goal's
depth.

    MODE=<mode> [W=32] python docs/results/gpu_session37/insert_probe.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import numpy as np
import torch

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "sync_lift_session15"))
sys.path.insert(0, str(HERE.parent / "sync_drift_session31"))
sys.path.insert(0, str(HERE.parent / "gpu_session32"))
from insert import INSERT, PRE_INSERT, peg_in_hole  # noqa: E402
from policy_io import load_ppo, set_delta_goal, sync_env  # noqa: E402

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
    elif mode.startswith(("sq=", "sqL=")):
        hand, value = (left, mode[4:]) if mode.startswith("sqL=") else (right, mode[3:])
        env.squeeze[INSERT, torch.as_tensor(hand.flexion_actuators())] = float(value)


def hold_targets(env, mode: str) -> None:
    """MODE holdhand / holdleft: wrap the env's targets so that the left hand's (or robot's) joint targets stay,
    in each world through its insert, at what they were on its first insert step."""
    if mode not in ("holdhand", "holdleft"):
        return
    left = env.sim.info.robots[0]
    ids = torch.as_tensor(list(left.actuator_ids) if mode == "holdleft" else list(left.actuator_ids)[left.n_arm:])
    inner = env.targets_and_velocity
    held = {"q": torch.zeros(env.n, len(ids)), "on": torch.zeros(env.n, dtype=torch.bool)}

    def wrapped(residual):
        target, qd = inner(residual)
        ins = env.seg == INSERT
        new = ins & ~held["on"]
        held["q"][new] = target[new][:, ids]
        held["on"] = ins
        target[:, ids] = torch.where(ins.unsqueeze(1), held["q"], target[:, ids])
        if qd is not None:
            qd[:, ids] = torch.where(ins.unsqueeze(1), torch.zeros(()), qd[:, ids])
        return target, qd
    env.targets_and_velocity = wrapped


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n, mode = int(os.environ.get("W", "32")), os.environ.get("MODE", "none")
    env = sync_env(n, overrides, os.environ.get("PROCESSED", ".bench/processed_sync_smooth"), noise=True)
    ppo = load_ppo(env, ck)
    set_delta_goal(env, DELTA)
    keep = residual_mask(env, mode)
    apply_prior_and_squeeze(env, mode)
    hold_targets(env, mode)
    g = {o: env.subgoals.prior.goals[o][INSERT].cpu().numpy() for o in ("base", "peg")}  # [K, 3]
    base_goal_z = g["base"].mean(0)[2]  # the base goal's centroid height
    low = np.full(n, np.nan)  # the base's lowest centroid height against its goal's in the insert
    deepest = np.full(n, np.nan)  # the deepest the peg's end got into the hole (base frame, mm)
    base_local = np.asarray(env.sim.info.object("base").keypoints_local)
    hole_top, hole_r = float(os.environ.get("HOLE_TOP", "0.05")), 1e3 * float(os.environ.get("HOLE_R", "0.013"))
    goal_depth = peg_in_hole(base_local, g["base"], g["peg"], hole_top)[1]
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
        d = {o: np.linalg.norm(kp[o] - g[o], axis=-1).mean(-1) for o in g}
        low = np.where(in_insert, np.fmin(low, kp["base"].mean(1)[:, 2] - base_goal_z), low)
        for w in np.flatnonzero(in_insert):
            lat, dep, _ = peg_in_hole(base_local, kp["base"][w], kp["peg"][w], hole_top)
            if lat < hole_r:
                deepest[w] = np.fmax(deepest[w], dep)
        hit |= in_insert & (d["base"] < DELTA) & (d["peg"] < DELTA)
        running &= ~nxt["done"].squeeze(-1)
        if not running.any():
            break
        td = nxt.clone()
    ok = ~np.isnan(low)
    deep = np.nan_to_num(deepest[ok], nan=-np.inf)  # never over the hole: not in at all
    print(f"{mode}: {ok.sum()} of {n} reached the insert; the base's lowest against its goal, median "
          f"{1e3 * np.median(low[ok]):.1f} mm; the deepest the peg's end got into the hole, median {np.median(deep):.1f} mm "
          f"(most {deep.max():.1f}; the goal's {goal_depth:.1f}); both objects within {1e3 * DELTA:.1f} mm: {hit.sum()}; "
          f"the end within it of the goal's depth: {(deep > goal_depth - 1e3 * DELTA).sum()}")


if __name__ == "__main__":
    main()
