"""Where a policy's action means sit against the residual clip, per segment and per joint group. Over W worlds
at the demo's object poses (actions sampled as in training, the checkpoint's curricula), at every step of every
world, the policy's mean action (the Gaussian's loc, before the env clips it at method.residual_clip) is binned
by the world's segment; per segment and group (each robot's arm and hand) it prints the share of means past the
clip (ppo/beyond_bound's count, split up) and, for the arm joints, the median mean in units of the clip and the
median excess past it in units of the policy's std (how far exploration is from reaching inside the clip).

    [W=16] python docs/results/sync_align_session27/segment_means.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "sync_lift_session15"))
from policy_io import load_ppo, zero_noise_env  # noqa: E402


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n = int(os.environ.get("W", "16"))
    env = zero_noise_env(n, overrides)
    ppo, clip = load_ppo(env, ck), float(env.cfg.residual_clip)
    groups = {}
    for i, r in enumerate(env.sim.info.robots):
        ids = list(r.actuator_ids)
        groups[f"robot{i} arm"] = ids[:r.n_arm]
        groups[f"robot{i} hand"] = ids[r.n_arm:]
    locs, scales, segs = [], [], []
    alive = torch.ones(n, dtype=torch.bool)
    torch.manual_seed(0)
    td = env.reset()
    for _ in range(int(env.prior.duration / env.dt * 3)):
        out = ppo.act(td.clone())
        locs.append(out["loc"][alive])
        scales.append(out["scale"][alive])
        segs.append(env.seg[alive].clone())
        td["action"] = out["action"]
        nxt = env.step(td)["next"]
        alive &= ~nxt["done"].reshape(-1)
        if not alive.any():
            break
        td = nxt.clone()
    loc, scale, seg = torch.cat(locs), torch.cat(scales), torch.cat(segs)
    print(f"{ck}: {loc.shape[0]} world-steps, clip {clip} rad; share of means past the clip overall "
          f"{float((loc.abs() > clip).float().mean()):.2f}")
    names = [sp.label for sp in env.task.segments]
    for s in seg.unique().tolist():
        m = seg == s
        label = names[s]
        parts = []
        for g, ids in groups.items():
            x = loc[m][:, ids]
            parts.append(f"{g} {float((x.abs() > clip).float().mean()):.2f}")
        print(f"  {label} ({int(m.sum())} world-steps): past the clip " + ", ".join(parts))
        for g, ids in groups.items():
            if not g.endswith("arm"):
                continue
            x, sd = loc[m][:, ids], scale[m][:, ids]
            excess = ((x.abs() - clip).clamp(min=0) / sd).median(0).values
            print(f"    {g}: median mean / clip {[round(v, 2) for v in (x / clip).median(0).values.tolist()]}; "
                  f"median excess / std {[round(v, 1) for v in excess.tolist()]}")


if __name__ == "__main__":
    main()
