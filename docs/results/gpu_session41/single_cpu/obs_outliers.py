"""Why single_one_step's GPU run on rigid objects lost its inserts (iterations 373-412 completed 606, then none): in
those iterations ppo/kl_before_update (the KL between the rollout's policy and the same parameters under the updated
observation normaliser, before any gradient step) rose from ~1e-5 to 0.4-7.8 and the value loss from ~0.003 to
0.6-2.5. W randomized worlds of CPU MuJoCo on the rigid-object scene, a draw of the checkpoint's policy as in
training: per segment, the largest |normalised observation| (the checkpoint's own normaliser) and which part of the
observation it is in, and the largest |qvel| (rad/s, m/s).

    [W=32] python docs/results/gpu_session41/single_cpu/obs_outliers.py <checkpoint.pt> [overrides]
"""
import os
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "sync_lift_session15"))
from policy_io import first_episodes, load_ppo, sync_env  # noqa: E402


def feature_groups(env) -> list[str]:
    """A name per observation feature, in ResidualEnv.observe's order."""
    rd = env.reader.read()
    names = ["q"] * rd.q.shape[1] + ["qd"] * rd.qd.shape[1]
    for o in env.reader.objects:
        names += [f"{o} keypoints"] * rd.kp[o][0].numel()
    for o in env.reader.objects:
        names += [f"{o} velocity"] * rd.vel[o].shape[1]
    names += ["segment"] * env.prior.num_segments + ["phase"] + ["demo action"] * env.nu + ["demo action next"] * env.nu
    for o in env.reader.objects:
        names += [f"{o} goal keypoints"] * rd.kp[o][0].numel()
    P = env.subgoals.palms(rd).flatten(1).shape[1]
    names += ["palm"] * P + ["reach target - palm"] * P
    assert len(names) == env.obs_dim, (len(names), env.obs_dim)
    return names


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n, task = int(os.environ.get("W", "32")), os.environ.get("TASK", "single_one_step")
    env = sync_env(n, overrides, os.environ.get("PROCESSED", f".bench/processed_{task}_smooth"), noise=True, task=task)
    ppo = load_ppo(env, ck)
    names = feature_groups(env)
    labels = list(env.prior.labels)
    worst = {lb: (0.0, "", 0.0) for lb in labels}  # segment -> (max |z|, its feature, max |qvel|)
    big = {lb: 0 for lb in labels}  # worlds-steps with some |z| > 10
    steps = {lb: 0 for lb in labels}
    torch.manual_seed(0)

    def act(td):
        return ppo.act(td.clone())["action"]

    for seg, _t, nxt, running in first_episodes(env, act):
        z = ppo.obs_normalizer(nxt["observation"]).abs()  # [N, O]
        zmax, zi = z.max(1)
        speed = env.sim.get("qvel").abs().max(1).values  # any joint's (rad/s) or free body's component (m/s, rad/s)
        for w in running.nonzero().flatten().tolist():
            lb = labels[int(seg[w])]
            steps[lb] += 1
            big[lb] += int(zmax[w] > 10)
            m, f, s = worst[lb]
            worst[lb] = (max(m, float(zmax[w])), names[int(zi[w])] if float(zmax[w]) > m else f, max(s, float(speed[w])))
    print(f"{ck}: {n} worlds of {task}, a draw of the policy; " + " ".join(overrides))
    print("  segment | world-steps | largest |normalised obs| | in | steps with one > 10 | largest |qvel| (rad/s, m/s)")
    for lb in labels:
        m, f, s = worst[lb]
        print(f"  {lb} | {steps[lb]} | {m:.1f} | {f or '-'} | {big[lb]} | {s:.2f}")
    std = ppo.obs_normalizer.std.cpu().numpy()
    small = np.argsort(std)[:8]
    print("  the normaliser's smallest scales: " + ", ".join(f"{names[i]} {std[i]:.3f}" for i in small))


if __name__ == "__main__":
    main()
