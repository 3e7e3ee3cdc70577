"""How often the deterministic policy's mean residual lies past the env's clip (method.residual_clip), on the
arms and on the fingers: N worlds from the eval's randomized initial poses, the first STEPS control steps
(worlds that end are reset and go on). Past the clip the executed action is the same whatever the
exploration noise, so no learning signal reaches that mean (learning_log.md, session 20).

    python docs/results/sync_align_session20/saturation.py CKPT [N=16] [STEPS=150] [hydra overrides...]
"""
import sys

import torch
from trace_align import build  # this folder is on sys.path when run as a script


def main(ckpt, n="16", steps="150", *overrides):
    env, ppo, _ = build(ckpt, int(n), list(overrides))
    clip = env.cfg.residual_clip
    robots = env.sim.info.robots
    groups = {"arm": [i for r in robots for i in r.actuator_ids[:r.n_arm]],
              "fingers": [i for r in robots for i in r.actuator_ids[r.n_arm:]]}
    td, means = env.reset(), []
    for _ in range(int(steps)):
        with torch.no_grad():
            td["action"] = ppo.act_inference(td["observation"])
        means.append(td["action"].clone())
        _, td = env.step_and_maybe_reset(td)
    mean = torch.stack(means)  # [T, N, nu]
    print(f"checkpoint {ckpt}; {n} worlds x {steps} steps; residual clip {clip} rad")
    for name, ix in groups.items():
        a = mean[..., ix].abs()
        print(f"{name}: |mean| median {a.median():.3f} rad, 90th percentile {a.quantile(0.9):.3f}, max {a.max():.3f}; "
              f"past the clip {100 * (a > clip).float().mean():.0f} %")


if __name__ == "__main__":
    main(*sys.argv[1:])
