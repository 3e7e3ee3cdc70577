"""Physics, environment and training throughput of the residual env, with the CPU backend's figure from the same run.

    python benchmarks/train_throughput.py --scene .bench/train_sync_scene.pkl --processed .bench/processed_sync \
        --worlds 4096,8192,16384 --out results/

For each world count on ``--sim`` (default mujoco_warp on CUDA): physics steps/s (the actuator model
and ``sim.step`` alone, ``decimation`` substeps per control step), environment steps/s
(``step_and_maybe_reset`` with random residuals: physics + observations + rewards + sub-goals +
resets) and training steps/s (one PPO iteration: 24 policy steps per world + the update). Then the
same three on the CPU backend (``sim=mujoco``, one thread per core) for the ratio. Warm-up first;
timed after ``torch.cuda.synchronize()``.

``--cuda-graph``: each world count twice, the env calls launched one kernel at a time and replayed as
CUDA graphs (``env.cuda_graph=true``, demobot/envs/step_graph.py), and a check that both give the same
rollout: from one saved state, the same residuals for ``--check-steps`` steps, the largest observation
difference and whether the done flags agree, beside the same for two eager runs (mujoco_warp is not
bitwise reproducible). ``--cpu-worlds 0`` skips the CPU backend. ``--ppo-graph``: the second row also replays the PPO
minibatch step as a CUDA graph (``ppo.cuda_graph=true``, demobot/rl/ppo.py). ``--fast``: one more row, the
PPO graph with Adam's fused kernel and TF32 matrix products (``ppo.fused_adam=true ppo.matmul_precision=high``)
and the env uncaptured.

``--warm-start <policy.pt> --drive-steps K`` (with ``--overrides`` for the run's own settings): every row starts
from that policy and first runs it K control steps, so the timings are from the states a training run steps
(most worlds in the lift and the align, hands closed on the objects) instead of s0, where the worlds stand at
the prior's first frame; each such row lists the share of worlds in each segment.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import torch  # noqa: E402

from demobot.rl.ppo import GPU_FAST, as_overrides  # noqa: E402


def _sync(device):
    if torch.device(device).type == "cuda":
        torch.cuda.synchronize()


def graph_check(env, steps: int) -> dict:
    """The same rollout launched eagerly and replayed from graphs (after the warm-up that captured them)."""
    dev = env.device
    td = env.reset()
    gen = torch.Generator(device="cpu").manual_seed(1)
    actions = [(0.05 * torch.randn(env.n, env.nu, generator=gen)).to(dev) for _ in range(steps)]
    state = env.state_dict()

    def rollout(graph: bool):
        env.load_state_dict(state)
        env._step_call.enabled = env._reset_call.enabled = graph and dev.type == "cuda"  # CPU: both eager
        out, t = [], td.clone()
        for a in actions:
            t["action"] = a
            stepped, t = env.step_and_maybe_reset(t)
            out.append((stepped["next", "observation"].clone(), stepped["next", "done"].clone()))
        return out

    def compare(a, b):
        return (max(float((x[0] - y[0]).abs().max()) for x, y in zip(a, b)),
                all(bool(torch.equal(x[1], y[1])) for x, y in zip(a, b)))

    # eager twice as well: mujoco_warp's float atomics are not bitwise reproducible, and contacts amplify
    # that, so the graph's difference means something only next to eager's own run-to-run difference
    eager, eager_again, graph = rollout(False), rollout(False), rollout(True)
    diff, same_done = compare(eager, graph)
    diff_eager, same_done_eager = compare(eager, eager_again)
    return {"check_steps": steps, "max_obs_diff": diff, "done_flags_equal": same_done,
            "eager_repeat_max_obs_diff": diff_eager, "eager_repeat_done_flags_equal": same_done_eager,
            "graphs_captured": env._step_call.captures + env._reset_call.captures}


def drive(trainer, steps: int) -> dict:
    """Step the trainer's policy (sampled, as in training) ``steps`` control steps from where its env stands, so
    the timings after start from the states a training run steps (hands closed on objects, contact-rich), not
    from s0; returns the share of worlds in each segment then."""
    env = trainer.env
    with torch.no_grad():
        for _ in range(steps):
            td = trainer.ppo.act(trainer.td)
            _, trainer.td = env.step_and_maybe_reset(td)
    share = torch.bincount(env.seg, minlength=env.prior.num_segments).float() / env.n
    return dict(zip(env.prior.labels, [round(float(x), 3) for x in share]))


def measure(cfg_overrides: list[str], processed: str, n: int, steps: int, iterations: int,
            check_steps: int = 0, drive_steps: int = 0) -> dict:
    import tempfile

    from hydra import compose, initialize_config_dir

    from demobot import plugin_loader
    from demobot.app import CONF_DIR
    from demobot.envs.build import make_env
    from demobot.rl.trainer import Trainer

    plugin_loader.load_builtin()
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["+task=sync", *cfg_overrides, "train.export=false"])
    plugin_loader.load_all(cfg.plugins.modules)  # a run's own plug-ins (--overrides; the repo root is on sys.path)
    env = make_env(cfg, n, processed)
    with tempfile.TemporaryDirectory() as tmp:
        trainer = Trainer(cfg, env, Path(tmp))  # resets the env (and loads train.warm_start, if set)
        segments = drive(trainer, drive_steps) if drive_steps else None
        out = _timings(trainer, steps, iterations, check_steps, policy_actions=bool(drive_steps))
    if segments is not None:
        out.update(drive_steps=drive_steps, segment_share=segments)
    return out


def _timings(trainer, steps: int, iterations: int, check_steps: int, policy_actions: bool) -> dict:
    """Physics, env and training steps/s from where the trainer's env stands. The env row's residuals are the
    policy's (``policy_actions``: the driven rows, so the worlds stay where training has them) or 0.05-rad noise."""
    env = trainer.env
    dev, n = env.device, env.n
    def action(td):
        if policy_actions:
            with torch.no_grad():
                return trainer.ppo.act(td)["action"]
        return 0.05 * torch.randn(n, env.nu, device=dev)

    target = env.demo_action()
    control = env.c.actuator.control(target)
    for _ in range(3):  # warm-up: kernel compilation, graph capture
        env.sim.step(env.cfg.decimation, control)
    _sync(dev)
    t0 = time.perf_counter()
    for _ in range(steps):
        env.sim.step(env.cfg.decimation, control)
    _sync(dev)
    physics = n * steps * env.cfg.decimation / (time.perf_counter() - t0)

    td = trainer.td
    for _ in range(3):
        td["action"] = action(td)
        _, td = env.step_and_maybe_reset(td)
    _sync(dev)
    t0 = time.perf_counter()
    for _ in range(steps):
        td["action"] = action(td)
        _, td = env.step_and_maybe_reset(td)
    _sync(dev)
    env_sps = n * steps / (time.perf_counter() - t0)
    trainer.td = td
    check = graph_check(env, check_steps) if check_steps and env.cfg.cuda_graph else {}

    trainer.run(iterations=trainer.iteration + 1)  # warm-up
    t0 = time.perf_counter()
    trainer.run(iterations=trainer.iteration + iterations)
    _sync(dev)
    train_sps = n * trainer.ppo_cfg.num_steps_per_env * iterations / (time.perf_counter() - t0)
    return {"worlds": n, "sim": env.sim.name, "device": str(dev), "cuda_graph": bool(env.cfg.cuda_graph),
            "physics_steps_per_s": physics, "env_steps_per_s": env_sps, "train_steps_per_s": train_sps, **check}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", required=True, help="scene file written by Scene.save")
    ap.add_argument("--processed", required=True, help="processed-demo folder of the sync task")
    ap.add_argument("--worlds", default="4096,8192,16384")
    ap.add_argument("--sim", default="mujoco_warp")
    ap.add_argument("--cpu-worlds", type=int, default=64)
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--iterations", type=int, default=3)
    ap.add_argument("--out", default=None)
    ap.add_argument("--cuda-graph", action="store_true", help="each world count eager and as CUDA graphs")
    ap.add_argument("--check-steps", type=int, default=10)
    ap.add_argument("--ppo-graph", action="store_true",
                    help="the second row of each world count also captures the PPO minibatch step (ppo.cuda_graph)")
    ap.add_argument("--fast", action="store_true",
                    help="a last row per world count: PPO graph + fused Adam + TF32, env uncaptured")
    ap.add_argument("--overrides", default="", help="more Hydra overrides for every row, space-separated "
                    "(a training run's settings, e.g. its reward plug-ins and curricula)")
    ap.add_argument("--warm-start", default=None, help="a policy-only checkpoint every row's policy starts from")
    ap.add_argument("--drive-steps", type=int, default=0,
                    help="control steps that policy runs before the timings (the states training steps)")
    args = ap.parse_args()
    common = [f"scene_file={args.scene}", *args.overrides.split()]
    if args.warm_start:
        common.append(f"train.warm_start={args.warm_start}")
    gpu = "cuda" if torch.cuda.is_available() else "cpu"
    rows = []
    # (env graph, PPO graph) per row: the eager row, then the graphed one
    modes = [(False, False)] + ([(args.cuda_graph, args.ppo_graph)] if args.cuda_graph or args.ppo_graph else [])
    modes += [(False, "fast")] if args.fast else []
    fast = as_overrides(GPU_FAST)
    for n in [int(x) for x in args.worlds.split(",") if x]:
        for graph, ppo_graph in modes:
            ppo = fast if ppo_graph == "fast" else [f"ppo.cuda_graph={ppo_graph}"]
            rows.append(measure(common + [f"sim={args.sim}", f"device={gpu}", f"env.cuda_graph={graph}", *ppo],
                                args.processed, n, args.steps, args.iterations, args.check_steps if graph else 0,
                                args.drive_steps))
            torch.set_float32_matmul_precision("highest")  # the fast row set it for the process
            rows[-1]["ppo_cuda_graph"] = ppo_graph
            if not (graph or ppo_graph):
                eager = rows[-1]
            else:  # the ratio against this world count's eager row, measured just before in the same process
                for k in ("env_steps_per_s", "train_steps_per_s"):
                    rows[-1][k.replace("_per_s", "_vs_eager")] = rows[-1][k] / eager[k]
            print(json.dumps(rows[-1]), flush=True)
    cpu = None
    if args.cpu_worlds:
        cpu = measure(common + ["sim=mujoco", "device=cpu"], args.processed, args.cpu_worlds,
                      max(5, args.steps // 5), 1, drive_steps=args.drive_steps)
        print(json.dumps(cpu), flush=True)
        for r in rows:
            for k in ("physics_steps_per_s", "env_steps_per_s", "train_steps_per_s"):
                r[k.replace("_per_s", "_vs_cpu")] = r[k] / cpu[k]
    card = torch.cuda.get_device_name(0) if torch.cuda.is_available() else platform.processor()
    result = {"card": card, "cpu_cores": os.cpu_count(), "cpu_backend": cpu, "rows": rows,
              "torch": torch.__version__}
    print(json.dumps(result, indent=2))
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        (Path(args.out) / "train_throughput.json").write_text(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
