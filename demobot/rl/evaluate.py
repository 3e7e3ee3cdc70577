"""Evaluation: episodes from s0 with randomized initial object poses, the deterministic policy (its mean).

Every world runs its episodes back to back until ``episodes`` have finished; the first episode of
world ``record_world`` (default 0) is recorded (joint positions per control step) for the rollout video. Resets always go to s0
(``reset=initial`` with the run's object randomisation), whatever the training reset was.
"""
from __future__ import annotations

import math

import torch


@torch.no_grad()
def evaluate(env, policy, episodes: int, record_world: int = 0) -> dict:
    """``policy(obs [N, obs_dim]) -> residual [N, nu]``. Returns per-episode outcomes and their summary."""
    n = env.n
    per_world = math.ceil(episodes / n)
    done_count = torch.zeros(n, dtype=torch.long)
    env.stats.clear()
    td = env.reset()
    frames, recording = [env.sim.get("qpos")[record_world].detach().cpu().double().numpy().copy()], True
    max_steps = per_world * int(env.episode_timeout / env.dt + 2) * (env.prior.num_segments + 1)
    steps = 0
    while (done_count < per_world).any():
        td["action"] = policy(td["observation"])
        out, td = env.step_and_maybe_reset(td)
        done = out["next", "done"].reshape(n).cpu()
        if recording:
            if done[record_world]:
                recording = False
            else:
                frames.append(env.sim.get("qpos")[record_world].detach().cpu().double().numpy().copy())
        done_count += done.long()
        steps += 1
        if steps > max_steps:  # every segment times out, so this only guards against a broken env
            raise RuntimeError(f"eval: {episodes} episodes did not finish in {max_steps} steps")
    ep = {k: torch.cat([f[k] for f in env.stats.finished]) for k in env.stats.finished[0]}
    # each world's first per_world episodes, then the first `episodes` of those in world order. `finished`
    # is in the order episodes ended: cutting that list would keep the short episodes (early failures)
    # and drop the long ones whenever per_world > 1
    worlds = ep["world"].tolist()
    seen = [0] * n
    kept = []
    for i, w in enumerate(worlds):
        if seen[w] < per_world:
            kept.append(i)
            seen[w] += 1
    idx = torch.tensor(sorted(kept, key=lambda i: (worlds[i], i))[:episodes], dtype=torch.long)
    sub = ep["subgoals"][idx].float()
    env.stats.clear()
    return {
        "episodes": int(len(idx)), "sub_goals": env.prior.num_segments,
        "subgoals_reached_mean": float(sub.mean()), "subgoals_reached_std": float(sub.std(unbiased=False)),
        "success_rate": float(ep["success"][idx].float().mean()),
        "per_episode": {"subgoals": sub.long().tolist(), "success": ep["success"][idx].tolist(),
                        "return": [round(float(x), 2) for x in ep["return"][idx]],
                        "dropped": ep["dropped"][idx].tolist(), "timeout": ep["timeout"][idx].tolist()},
        "qpos_recorded": frames,
    }
