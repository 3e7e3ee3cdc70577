"""Why the base sinks in the left hand in sync's insert, by what-ifs on the physics and the left robot's gains:
``insert_probe.probe`` (eval's reset noise, the checkpoint's mean action, the goal threshold at 6.7 mm) on CPU MuJoCo
with the model changed per PHYS, a comma list of

    noslip=<n>      opt.noslip_iterations (0 as trained; mujoco_warp has the noslip pass too)
    iterations=<n>  opt.iterations, the main solver's (10 as trained)
    friction=<mu>   the objects' colliders' sliding friction (1 as trained; MuJoCo takes the larger of two geoms')
    torsion=<m>     their torsional friction (0.01 m as trained), which alone resists a pivot about a two-finger pinch
    condim=<n>      their contact dimension (4 as trained: sliding and torsional; 6 adds rolling)
    timeconst=<s>   every geom's contact solref time constant (0.02 as trained, MuJoCo's default; 2 timesteps at least)
    handkp=<x>      the left hand's PD gain and torque limit times x
    armkp=<x>       the left arm's PD gains (kp and kd) times x
    mass=<x>        the base's mass and inertia times x

(``PHYS=`` empty: as trained), from the episode's start, or with FROM=insert only in the worlds in the insert (the
model and actuator changes; the pre-insert then runs as trained, so the same worlds come to the insert in the same
states), and MODE as ``insert_probe``'s (default none). Each line: insert_probe's summary, then
medians over the worlds that reached the insert, from the insert's first step: the largest drop of the base against
the left palm (heights) and of the palm itself; the largest move of the base in the palm's frame (the slip in the
grasp, which a turning palm does not fake) and its lowest height part, and its largest turn there; the palm's
largest turn; and how many trials reached 0, 1, ... sub-goals in their first episode.

    PHYS=noslip=10 [FROM=insert] [MODE=none] [W=32] python docs/results/sync_grip_session38/grip_whatif.py <checkpoint.pt> [overrides]
"""
import copy
import os
import sys
from pathlib import Path

import mujoco
import numpy as np
import torch

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "gpu_session37"))
sys.path.insert(0, str(HERE.parent / "sync_lift_session15"))
sys.path.insert(0, str(HERE.parent / "sync_drift_session31"))
sys.path.insert(0, str(HERE.parent / "gpu_session32"))
from insert import INSERT  # noqa: E402
from insert_probe import DELTA, apply_prior_and_squeeze, hold_targets, probe, residual_mask, summary  # noqa: E402
from policy_io import first_subgoals, load_ppo, set_delta_goal, sync_env  # noqa: E402

from demobot.scene.info import is_collider  # noqa: E402
from demobot.sim import mujoco_cpu  # noqa: E402


def apply(env, key: str, value: float) -> None:
    """One PHYS change on the CPU model (shared by every world's MjData) or the actuator."""
    m, left = env.sim.model, env.sim.info.robots[0]
    arm, hand = (torch.as_tensor(list(left.actuator_ids)[s]) for s in (slice(0, left.n_arm), slice(left.n_arm, None)))
    if key == "noslip":
        m.opt.noslip_iterations = int(value)
    elif key == "iterations":
        m.opt.iterations = int(value)
    elif key in ("friction", "torsion", "condim"):  # on the objects' colliders
        bodies = {o.body for o in env.sim.info.objects}
        ids = [g for g in range(m.ngeom) if m.geom_bodyid[g] in bodies and is_collider(m, g)]
        if key == "condim":
            m.geom_condim[ids] = int(value)
        else:  # sliding (1 as trained) or torsional (0.01 m) friction
            m.geom_friction[ids, 0 if key == "friction" else 1] = value
    elif key == "timeconst":
        m.geom_solref[:, 0] = value
    elif key == "handkp":
        env.c.actuator.kp[hand] *= value
        env.c.actuator.effort[hand] *= value
    elif key == "armkp":
        env.c.actuator.kp[arm] *= value
        env.c.actuator.kd[arm] *= value
    elif key == "mass":
        b = env.sim.info.object("base").body
        m.body_mass[b] *= value
        m.body_inertia[b] *= value
        mujoco.mj_setConst(m, mujoco.MjData(m))  # the inverse weights the constraints' softness scales with
    else:
        raise SystemExit(f"PHYS: unknown change '{key}' (noslip, iterations, friction, torsion, condim, timeconst, handkp, "
                         "armkp, mass)")


class InsertOnly:
    """Stands in for the ``mujoco`` module in the CPU sim: mj_step with ``model`` (the changed copy) for the worlds
    whose segment is the insert, the env's own model elsewhere, so that every world comes to the insert as trained."""

    def __init__(self, env, model):
        self.env, self.model = env, model
        self.world = {id(d): i for i, d in enumerate(env.sim.datas)}

    def __getattr__(self, name):
        return getattr(mujoco, name)

    def mj_step(self, m, d):
        mujoco.mj_step(self.model if int(self.env.seg[self.world[id(d)]]) == INSERT else m, d)


def insert_only_gains(env, changed: dict, trained: dict) -> None:
    """The actuator's kp, kd and effort per world: ``changed`` in the insert, ``trained`` elsewhere (a [nu] gain
    broadcasts against the [N, nu] joints, but the motor's parameter draws take its length, so it stays [nu] between calls)."""
    act, torque = env.c.actuator, env.c.actuator.torque

    def per_world(q, qd, q_des, qd_des=None):
        ins = (env.seg == INSERT).to(q.device)[:, None]
        for k in trained:
            setattr(act, k, torch.where(ins, changed[k], trained[k]))
        try:
            return torque(q, qd, q_des, qd_des)
        finally:
            for k, v in trained.items():
                setattr(act, k, v)
    for k, v in trained.items():
        setattr(act, k, v)
    act.torque = per_world


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    phys = [kv.split("=") for kv in os.environ.get("PHYS", "").split(",") if kv]
    insert_only = os.environ.get("FROM", "start") == "insert"
    env = sync_env(int(os.environ.get("W", "32")), overrides, os.environ.get("PROCESSED", ".bench/processed_sync_smooth"),
                   noise=True)
    ppo = load_ppo(env, ck)
    set_delta_goal(env, DELTA)
    act, gains = env.c.actuator, ("kp", "kd", "effort")
    trained = env.sim.model, {k: getattr(act, k).clone() for k in gains}
    if insert_only:  # the changes go to a copy of the model that only the insert's worlds step with
        env.sim.model = copy.deepcopy(trained[0])
    for key, value in phys:
        apply(env, key, float(value))
    if insert_only:
        mujoco_cpu.mujoco, env.sim.model = InsertOnly(env, env.sim.model), trained[0]
        insert_only_gains(env, {k: getattr(act, k).clone() for k in gains}, trained[1])
    mode = os.environ.get("MODE", "none")  # insert_probe's modes, as there
    apply_prior_and_squeeze(env, mode)
    hold_targets(env, mode)
    r = probe(env, ppo, residual_mask(env, mode))
    ok = ~np.isnan(r["low"])
    # (a world with no finished episode counts 0)
    counts = np.bincount(np.maximum(first_subgoals(env), 0), minlength=env.prior.num_segments + 1)
    med = {k: np.median(r[k][ok]) if ok.any() else np.nan
           for k in ("slip", "palm_drop", "grip_slip", "grip_drop", "palm_turn", "grip_turn")}
    print(f"PHYS={os.environ.get('PHYS', '') or '(as trained)'}{' FROM=insert' if insert_only else ''}"
          f"{'' if mode == 'none' else f' MODE={mode}'}: {summary(r)}; "
          f"in the insert (medians) the base dropped {1e3 * med['slip']:.1f} mm against the left palm, the palm "
          f"{1e3 * med['palm_drop']:.1f} mm; in the palm's frame the base moved {1e3 * med['grip_slip']:.1f} mm "
          f"({1e3 * med['grip_drop']:.1f} mm down) and turned {med['grip_turn']:.1f} deg, the palm {med['palm_turn']:.1f} deg; "
          f"trials by sub-goals reached (0..{len(counts) - 1}): {counts.tolist()}")


if __name__ == "__main__":
    main()
