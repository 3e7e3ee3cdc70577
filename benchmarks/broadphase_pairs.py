"""How many geom pairs mujoco-warp's broad phase tests per world, by owner, and how many of the arm-arm
pairs a reach bound could exclude (issue 2: is excluding pairs that cannot touch a lever on GPU speed?).

    python benchmarks/broadphase_pairs.py [--task sync | --scene .bench/sync_scene.pkl]

The NXN broad phase launches one thread per world and filtered pair (``nxn_geom_pair_filtered``,
mujoco_warp/_src/io.py); CPU MuJoCo's sweep-and-prune does not pay per pair. The reach bound is
conservative: a geom lies within (the link offsets from its body up to the nearest body whose origin
never moves) + (its offset) + (its bounding radius) of that fixed origin, so two geoms whose fixed
origins are further apart than the sum can never touch.
"""
from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from sim_throughput import load_scene  # noqa: E402


def fixed_origins(m: mujoco.MjModel, samples: int = 50, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(bodies whose world origin stays put over random hinge angles, the origins at qpos0)."""
    d, rng, xs = mujoco.MjData(m), np.random.default_rng(seed), []
    hinges = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
    for _ in range(samples):
        for j in hinges:
            lo, hi = m.jnt_range[j] if m.jnt_limited[j] else (-np.pi, np.pi)
            d.qpos[m.jnt_qposadr[j]] = rng.uniform(lo, hi)
        mujoco.mj_kinematics(m, d)
        xs.append(d.xpos.copy())
    xs = np.array(xs)
    return np.ptp(xs, axis=0).max(axis=1) < 1e-9, xs[0]


def reach(m: mujoco.MjModel, fixed: np.ndarray, geom: int) -> tuple[int, float]:
    """(the geom's nearest fixed-origin body, the farthest the geom can get from that origin)."""
    b, r = m.geom_bodyid[geom], 0.0
    while not fixed[b]:
        r += float(np.linalg.norm(m.body_pos[b]))
        b = m.body_parentid[b]
    return b, r + float(np.linalg.norm(m.geom_pos[geom]) + m.geom_rbound[geom])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--task", default="sync")
    ap.add_argument("--scene", default=None, help="a scene file (Scene.save) instead of building --task")
    args = ap.parse_args()
    import mujoco_warp as mjw
    import warp as wp

    wp.config.quiet = True
    m = load_scene(args).model
    pairs = mjw.put_model(m).nxn_geom_pair_filtered
    pairs = np.asarray(pairs.numpy() if hasattr(pairs, "numpy") else pairs)
    fixed, origin = fixed_origins(m)

    def owner(g: int) -> str:
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, m.geom_bodyid[g]) or "world"
        return name.split("/")[0]

    # trees with a free joint (the objects) can be anywhere; the robots' trees hang from a fixed base
    free = {m.body_rootid[m.jnt_bodyid[j]] for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE}
    by_owner, excludable, bodies = Counter(), 0, set()
    for g1, g2 in pairs:
        o1, o2 = owner(g1), owner(g2)
        by_owner[" - ".join(sorted((o1, o2)))] += 1
        roots = {m.body_rootid[m.geom_bodyid[g]] for g in (g1, g2)}
        if len(roots) < 2 or roots & free or 0 in roots:  # the same robot, an object, or the table and floor
            continue
        (a1, r1), (a2, r2) = reach(m, fixed, g1), reach(m, fixed, g2)
        if np.linalg.norm(origin[a1] - origin[a2]) > r1 + r2:
            excludable += 1
            bodies.update(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, m.geom_bodyid[g]) for g in (g1, g2))
    print(f"{len(pairs)} broad-phase pairs per world, {m.ngeom} geoms")
    for k, v in by_owner.most_common():
        print(f"  {k:>14}: {v}")
    print(f"a reach bound excludes {excludable} of them ({100 * excludable / len(pairs):.1f} %), "
          f"between {sorted(bodies)}")


if __name__ == "__main__":
    main()
