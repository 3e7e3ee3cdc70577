"""Why the single-arm insert passes in training (segment/insert_success_rate 0.87) and never in the eval (0 of
164 that reach it): W randomized worlds of CPU MuJoCo (eval's reset noise, reset=initial as the eval has), the
checkpoint's thresholds, its first W episodes stepped by (a) the policy's mean, as the eval acts, and (b) a draw of
the policy as in training. Prints, per way of acting: where the episodes stopped, and in the insert segment the
closest mean keypoint distance to the goal that each world came (mm) against delta_goal.

    [W=32] [SOLREF=0.01,1] [SOLIMP=0.95,0.99,0.001] [TASK=single_one_step] [PROCESSED=.bench/processed_single_one_step_smooth] \\
        python docs/results/gpu_session40/single_cpu/mean_vs_sample.py <checkpoint.pt> [overrides]
"""
import os
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "sync_lift_session15"))
from policy_io import first_episodes, load_policy, sync_env  # noqa: E402


def stiff(env) -> None:
    """SOLREF="0.01,1" / SOLIMP="0.95,0.99,0.001": every geom's contact parameters set so in the CPU model (the
    scene file's are MuJoCo's defaults, 0.02,1 and 0.9,0.95,0.001)."""
    for key, field in (("SOLREF", "geom_solref"), ("SOLIMP", "geom_solimp")):
        if os.environ.get(key):
            vals = [float(v) for v in os.environ[key].split(",")]
            getattr(env.sim.model, field)[:, :len(vals)] = vals


def run(ck: str, overrides: list, sample: bool, n: int, task: str, processed: str) -> None:
    env = sync_env(n, overrides, processed, noise=True, task=task)
    stiff(env)
    act = load_policy(env, ck, sample=sample)
    torch.manual_seed(0)
    labels = list(env.prior.labels)
    last = len(labels) - 1
    closest = np.full(n, np.inf)  # mm, in the last segment
    stopped = [None] * n
    for seg, _seg_t, nxt, running in first_episodes(env, act):
        in_last = ((seg == last) & running).numpy()
        if in_last.any():  # the step does not reset (first_episodes): the readout is this step's end
            d = env.subgoals.quantities(env.reader.read(), env.seg).d_goal[:, 0].cpu().numpy() * 1e3  # [N] mm
            closest = np.where(in_last, np.minimum(closest, d), closest)
        done = nxt["done"].reshape(-1).cpu() & running
        for w in done.nonzero().flatten().tolist():
            stopped[w] = "success" if bool(env.success[w]) else labels[int(seg[w])]
    dg = 1e3 * env.thresholds()["delta_goal"]
    where = Counter(s or "unfinished" for s in stopped)
    reached = np.isfinite(closest)
    print(f"{'a draw' if sample else 'the mean'}: " + ", ".join(f"{k} {v}" for k, v in sorted(where.items()))
          + f"; {int(reached.sum())} in {labels[last]}, closest to the goal (mm, delta_goal {dg:.1f}): "
          + (f"median {np.median(closest[reached]):.1f}, min {closest[reached].min():.1f}, "
             f"under delta_goal {int((closest[reached] < dg).sum())}" if reached.any() else "-"))
    print("  per world (mm): " + " ".join(f"{c:.1f}" if np.isfinite(c) else "-" for c in closest))


def main() -> None:
    ck, overrides = sys.argv[1], sys.argv[2:]
    n, task = int(os.environ.get("W", "32")), os.environ.get("TASK", "single_one_step")
    processed = os.environ.get("PROCESSED", f".bench/processed_{task}_smooth")
    print(f"{ck}: {n} worlds of {task}, eval's reset noise" + "".join(
        f"; {k}={os.environ[k]}" for k in ("SOLREF", "SOLIMP") if os.environ.get(k)) + "".join(f"; {o}" for o in overrides))
    for sample in (False, True):
        run(ck, overrides, sample, n, task, processed)


if __name__ == "__main__":
    main()
