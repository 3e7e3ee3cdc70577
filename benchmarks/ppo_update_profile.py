"""Where a PPO iteration's update time goes, without an environment: a synthetic rollout [N, T] of the sync
task's sizes (observation 280, action 46) on the device, then ``PPO.update`` timed whole and by part.

    python benchmarks/ppo_update_profile.py --worlds 4096,16384 --out results/    # on the GPU machine
    python benchmarks/ppo_update_profile.py --device cpu --worlds 64                # here

Why: on one H100 a training iteration at 4,096 worlds took 1.89 s, of which collection was 0.56 s
(docs/results/gpu_session9/README.md): the update's 128 minibatch steps took about 10 ms each. Rows per
world count:

- ``update_s``: one ``PPO.update`` (GAE, value normalisation, 4 epochs x 32 minibatches), after a warm-up.
- ``returns_s``: its GAE part alone (``compute_returns``).
- ``step_ms``: (update - returns) / minibatch steps.
- ``fixed_schedule_step_ms``: the same with ``schedule=fixed``: no ``kl.item()`` per minibatch, the one
  host synchronisation inside the loop, so the host can run ahead of the GPU.
- ``host_step_ms``: the same loop with 8-wide networks and 16-sample minibatches on the CPU, i.e. the
  Python / TorchRL / tensordict cost of a step with no compute: what a GPU step cannot go below while
  the loop synchronises every step.
- ``graph_step_ms`` (and ``graph_update_s``, ``graph_returns_s``): the same with ``cuda_graph=True``: on a
  GPU the step replayed from a captured CUDA graph (captured in the warm-up update); on the CPU the same
  sync-free step uncaptured.
- ``graph_max_param_diff`` (GPU only): the largest parameter difference between the default and the graph
  path after one update from identical states and batch, a correctness check beside the timing (the
  capturable Adam rounds a little differently).
- ``fast_step_ms`` (and ``fast_update_s``, ``fast_returns_s``, ``fast_max_param_diff``): the graph path with
  Adam's fused kernel and TF32 matrix products (``fused_adam=True, matmul_precision="high"``), the levers on
  what is left of a graphed step (session 11: fp32 GEMMs and the multi-tensor Adam); torch's matmul
  precision is set back to "highest" after it.
- with ``--profile``: torch.profiler's top operators of one update by device time, into ``<out>/profile_<N>.txt``.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import torch  # noqa: E402
from tensordict import TensorDict  # noqa: E402

from demobot.rl.ppo import GPU_FAST as FAST  # noqa: E402
from demobot.rl.ppo import PPO, PPOConfig  # noqa: E402

OBS, ACT, T = 280, 46, 24  # the sync task's observation and residual sizes, the report's steps per env


def _sync(device: torch.device) -> None:
    if device.type == "cuda":
        torch.cuda.synchronize()


def rollout(ppo: PPO, n: int, obs_dim: int, device: torch.device) -> TensorDict:
    """A rollout-shaped batch [n, T] as the trainer builds it (actions sampled from the policy)."""
    obs = torch.randn(n * T, obs_dim, device=device)
    td = ppo.act(TensorDict({"observation": obs}, batch_size=[n * T], device=device)).reshape(n, T)
    flag = torch.zeros(n, T, 1, dtype=torch.bool, device=device)
    flag[:, -1] = torch.rand(n, 1, device=device) < 0.05  # a few episode ends, so GAE cuts somewhere
    td["next"] = TensorDict({"observation": torch.randn(n, T, obs_dim, device=device),
                             "reward": torch.randn(n, T, 1, device=device), "done": flag.clone(),
                             "terminated": flag.clone(), "truncated": torch.zeros_like(flag)},
                            batch_size=[n, T], device=device)
    return td


def time_update(cfg: PPOConfig, n: int, device: torch.device, obs_dim: int = OBS, act_dim: int = ACT,
                repeats: int = 3) -> tuple[float, float, int]:
    """(update seconds, GAE seconds, minibatch steps) of the fastest of ``repeats`` updates after a warm-up."""
    ppo = PPO(obs_dim, act_dim, cfg, device)
    ppo.update(rollout(ppo, n, obs_dim, device))  # warm-up: allocator, cuBLAS handles
    best_u = best_r = float("inf")
    for _ in range(repeats):
        batch = rollout(ppo, n, obs_dim, device)
        _sync(device)
        t0 = time.perf_counter()
        ppo.compute_returns(batch)
        _sync(device)
        best_r = min(best_r, time.perf_counter() - t0)
        t0 = time.perf_counter()
        ppo.update(batch)
        _sync(device)
        best_u = min(best_u, time.perf_counter() - t0)
    return best_u, best_r, cfg.num_learning_epochs * cfg.mini_batches(n * cfg.num_steps_per_env)


def graph_max_param_diff(n: int, device: torch.device, **graph_cfg) -> float:
    """Max |default - graph| over the parameters after one update of each from the same state and batch."""
    graph_cfg = graph_cfg or {"cuda_graph": True}
    default = PPO(OBS, ACT, PPOConfig(), device)
    graph = PPO(OBS, ACT, PPOConfig(**graph_cfg), device)  # (sets the matmul precision for both updates)
    batch = rollout(default, n, OBS, device)
    graph.load_state_dict(default.state_dict())  # after the rollout, which moved default's obs normaliser
    default.update(batch)
    graph.update(batch)
    torch.set_float32_matmul_precision("highest")
    return max(float((a - b).abs().max()) for a, b in zip(default.params, graph.params))


def profile_update(cfg: PPOConfig, n: int, device: torch.device, path: Path) -> None:
    from torch.profiler import ProfilerActivity, profile

    ppo = PPO(OBS, ACT, cfg, device)
    ppo.update(rollout(ppo, n, OBS, device))
    batch = rollout(ppo, n, OBS, device)
    acts = [ProfilerActivity.CPU] + ([ProfilerActivity.CUDA] if device.type == "cuda" else [])
    with profile(activities=acts) as prof:
        ppo.update(batch)
        _sync(device)
    key = "self_cuda_time_total" if device.type == "cuda" else "self_cpu_time_total"
    path.write_text(prof.key_averages().table(sort_by=key, row_limit=30))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worlds", default="4096,16384")
    ap.add_argument("--device", default="cuda" if torch.cuda.is_available() else "cpu")
    ap.add_argument("--profile", action="store_true", help="also write torch.profiler's table per world count")
    ap.add_argument("--out", default=None, help="folder for ppo_update_profile.json (+ profile_<N>.txt)")
    args = ap.parse_args()
    device = torch.device(args.device)
    out = Path(args.out) if args.out else None
    if out:
        out.mkdir(parents=True, exist_ok=True)

    # the host's share: the same loop with nothing to compute
    tiny = PPOConfig(hidden_dims=(8,), min_mini_batch_size=16)
    u, r, steps = time_update(tiny, 64, torch.device("cpu"), obs_dim=8, act_dim=4)
    host_step_ms = 1000 * (u - r) / steps
    print(f"host overhead (CPU, 8-wide nets, 16-sample minibatches): {host_step_ms:.2f} ms per minibatch step")

    rows = []
    for n in [int(w) for w in args.worlds.split(",")]:
        row = {"worlds": n, "device": str(device), "host_step_ms": host_step_ms}
        for name, cfg in (("", PPOConfig()), ("fixed_schedule_", PPOConfig(schedule="fixed")),
                          ("graph_", PPOConfig(cuda_graph=True)), ("fast_", PPOConfig(**FAST))):
            u, r, steps = time_update(cfg, n, device)
            torch.set_float32_matmul_precision("highest")  # FAST set it for the process
            row.update({f"{name}update_s": u, f"{name}returns_s": r, f"{name}step_ms": 1000 * (u - r) / steps,
                        "minibatch_steps": steps, "minibatch_size": n * T // (steps // cfg.num_learning_epochs)})
        row["samples_per_s_update_only"] = n * T / row["update_s"]
        graph_check = ""
        if device.type == "cuda":
            row["graph_max_param_diff"] = graph_max_param_diff(n, device)
            row["fast_max_param_diff"] = graph_max_param_diff(n, device, **FAST)
            graph_check = (f" (max parameter difference from the default path {row['graph_max_param_diff']:.1e}; "
                           f"fused Adam + TF32 {row['fast_max_param_diff']:.1e})")
        print(f"{n:>6} worlds: update {row['update_s']:.3f} s (GAE {row['returns_s']:.3f}), "
              f"{row['step_ms']:.2f} ms per minibatch step; fixed schedule {row['fixed_schedule_step_ms']:.2f} ms; "
              f"cuda_graph {row['graph_step_ms']:.2f} ms, + fused Adam + TF32 {row['fast_step_ms']:.2f} ms{graph_check}")
        if args.profile and out:
            profile_update(PPOConfig(), n, device, out / f"profile_{n}.txt")
        rows.append(row)
        result = {"device_name": torch.cuda.get_device_name(0) if device.type == "cuda" else "cpu",
                  "torch": torch.__version__, "rows": rows}
        if out:  # after every world count: a call cut short keeps its rows
            (out / "ppo_update_profile.json").write_text(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
