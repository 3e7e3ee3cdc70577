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
from policy_io import first_episodes, load_ppo, set_delta_goal, sync_env  # noqa: E402

from demobot.utils.rotations import quat_apply, quat_mul  # noqa: E402

DELTA = 0.0067
CONJ = torch.tensor([1.0, -1.0, -1.0, -1.0])  # a wxyz quaternion times this: its inverse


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


def angle_between(a: torch.Tensor, b: torch.Tensor) -> np.ndarray:
    """[N] degrees between two [N, 4] unit quaternions' rotations."""
    return np.degrees(2 * np.arccos(np.clip(np.abs((a * b).sum(-1).numpy()), 0, 1)))


def probe(env, ppo, keep: torch.Tensor) -> dict:
    """Eval's episodes of ``env`` under ``ppo``'s mean action, ``keep`` times it in the insert, to each world's first
    done (or 4 demo lengths): per world, over its insert, the base's lowest centroid height against its goal's
    (``low``, m), the deepest the peg's end got into the hole in the base's frame (``deepest``, mm; NaN never over
    the hole), the largest drop of the base against the left palm and of the palm itself from the insert's first step
    (``slip`` / ``palm_drop``, m, heights); ``grip_slip`` (m): the largest move of the base's centroid in the left
    palm's frame from there, in world axes at the insert's first step (so a turned palm is not counted as a slip),
    ``grip_drop`` (m) its lowest height component; ``palm_turn`` / ``grip_turn`` (deg): the palm's largest rotation
    from its first insert step, and the base's in the palm's frame (a base that pivots in the hand); ``hit``: both
    objects within DELTA of the insert's goal at one step; ``goal_depth``: the goal's depth (mm)."""
    n = env.n
    g = {o: env.subgoals.prior.goals[o][INSERT].cpu().numpy() for o in ("base", "peg")}  # [K, 3]
    base_goal_z = g["base"].mean(0)[2]  # the base goal's centroid height
    out = {k: np.full(n, np.nan) for k in ("low", "deepest", "slip", "palm_drop", "grip_slip", "grip_drop", "palm_turn",
                                           "grip_turn")}
    first = {k: np.full(n, np.nan) for k in ("rel", "palm")}  # at each world's first insert step
    # the base in the palm's frame, the palm's quat and the base's in the palm's frame, there
    first_local, first_q, first_rel_q = torch.zeros(n, 3), torch.zeros(n, 4), torch.zeros(n, 4)
    base_local = np.asarray(env.sim.info.object("base").keypoints_local)
    hole_top, hole_r = float(os.environ.get("HOLE_TOP", "0.05")), 1e3 * float(os.environ.get("HOLE_R", "0.013"))
    goal_depth = peg_in_hole(base_local, g["base"], g["peg"], hole_top)[1]
    hit = np.zeros(n, bool)

    def act(td):
        a = ppo.act_inference(td["observation"])
        return torch.where((env.seg == INSERT).unsqueeze(1), a * keep, a)
    for seg, _, _, running in first_episodes(env, act):
        in_insert = (seg == INSERT).numpy() & running.numpy()
        rd = env.reader.read()
        kp = {o: rd.kp[o].cpu().numpy() for o in g}
        d = {o: np.linalg.norm(kp[o] - g[o], axis=-1).mean(-1) for o in g}
        base_z, palm_z = kp["base"].mean(1)[:, 2], rd.palm[:, 0, 2].cpu().numpy()  # robot 0 (left) holds the base
        out["low"] = np.where(in_insert, np.fmin(out["low"], base_z - base_goal_z), out["low"])
        start = in_insert & np.isnan(first["rel"])
        first["rel"][start], first["palm"][start] = (base_z - palm_z)[start], palm_z[start]
        out["slip"] = np.where(in_insert, np.fmin(out["slip"], base_z - palm_z - first["rel"]), out["slip"])
        out["palm_drop"] = np.where(in_insert, np.fmin(out["palm_drop"], palm_z - first["palm"]), out["palm_drop"])
        q = rd.palm_quat[:, 0].cpu()
        local = quat_apply(q * CONJ, rd.kp["base"].mean(1).cpu() - rd.palm[:, 0].cpu())  # [N, 3] in the palm's frame
        st = torch.as_tensor(start)
        rel_q = quat_mul(q * CONJ, rd.quat["base"].cpu())  # the base's orientation in the palm's frame
        first_local[st], first_q[st], first_rel_q[st] = local[st], q[st], rel_q[st]
        moved = quat_apply(first_q, local - first_local).numpy()  # world axes as the insert began
        for k, v, f in (("grip_slip", np.linalg.norm(moved, axis=-1), np.fmax), ("grip_drop", moved[:, 2], np.fmin),
                        ("palm_turn", angle_between(q, first_q), np.fmax),
                        ("grip_turn", angle_between(rel_q, first_rel_q), np.fmax)):
            out[k] = np.where(in_insert, f(out[k], v), out[k])
        for w in np.flatnonzero(in_insert):
            lat, dep, _ = peg_in_hole(base_local, kp["base"][w], kp["peg"][w], hole_top)
            if lat < hole_r:
                out["deepest"][w] = np.fmax(out["deepest"][w], dep)
        hit |= in_insert & (d["base"] < DELTA) & (d["peg"] < DELTA)
    return {**out, "hit": hit, "goal_depth": goal_depth}


def summary(r: dict) -> str:
    """insert_probe's line for ``probe``'s result (what it printed before the probe was a function)."""
    low, n = r["low"], len(r["low"])
    ok = ~np.isnan(low)
    if not ok.any():
        return f"0 of {n} reached the insert"
    deep = np.nan_to_num(r["deepest"][ok], nan=-np.inf)  # never over the hole: not in at all
    return (f"{ok.sum()} of {n} reached the insert; the base's lowest against its goal, median "
            f"{1e3 * np.median(low[ok]):.1f} mm; the deepest the peg's end got into the hole, median {np.median(deep):.1f} mm "
            f"(most {deep.max():.1f}; the goal's {r['goal_depth']:.1f}); both objects within {1e3 * DELTA:.1f} mm: {r['hit'].sum()}; "
            f"the end within it of the goal's depth: {(deep > r['goal_depth'] - 1e3 * DELTA).sum()}")


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n, mode = int(os.environ.get("W", "32")), os.environ.get("MODE", "none")
    env = sync_env(n, overrides, os.environ.get("PROCESSED", ".bench/processed_sync_smooth"), noise=True)
    ppo = load_ppo(env, ck)
    set_delta_goal(env, DELTA)
    keep = residual_mask(env, mode)
    apply_prior_and_squeeze(env, mode)
    hold_targets(env, mode)
    print(f"{mode}: {summary(probe(env, ppo, keep))}")


if __name__ == "__main__":
    main()
