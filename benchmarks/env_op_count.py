"""How many torch operations one environment step launches (the profile behind env.cuda_graph).

    python benchmarks/env_op_count.py --scene .bench/train_sync_scene.pkl --processed .bench/processed_sync

Counts the top-level ``aten::`` operations of ``step_and_maybe_reset`` with torch's profiler (CPU
MuJoCo, so the simulator's own work is not among them): on a GPU each is at least one kernel launch,
issued one by one from Python, which a CUDA graph of the step replaces by one launch.
"""
from __future__ import annotations

import argparse
import collections
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import torch  # noqa: E402


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scene", required=True)
    ap.add_argument("--processed", required=True)
    ap.add_argument("--task", default="sync")
    ap.add_argument("--worlds", type=int, default=8)
    ap.add_argument("--steps", type=int, default=10)
    args = ap.parse_args(argv)
    from hydra import compose, initialize_config_dir
    from torch.profiler import ProfilerActivity, profile

    from demobot import plugin_loader
    from demobot.app import CONF_DIR
    from demobot.envs.build import make_env

    plugin_loader.load_builtin()
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=[f"+task={args.task}", "sim=mujoco", f"scene_file={args.scene}"])
    env = make_env(cfg, args.worlds, args.processed)
    td = env.reset()
    for _ in range(3):  # warm-up (the success-gated buffers are allocated on the first success)
        td["action"] = 0.05 * torch.randn(args.worlds, env.nu)
        _, td = env.step_and_maybe_reset(td)
    with profile(activities=[ProfilerActivity.CPU]) as prof:
        for _ in range(args.steps):
            td["action"] = 0.05 * torch.randn(args.worlds, env.nu)
            _, td = env.step_and_maybe_reset(td)
    ops = [e for e in prof.events() if e.name.startswith("aten::")
           and (e.cpu_parent is None or not e.cpu_parent.name.startswith("aten::"))]
    names = collections.Counter(e.name for e in ops)
    print(json.dumps({"task": args.task, "worlds": args.worlds, "steps": args.steps,
                      "top_level_aten_ops_per_step": len(ops) / args.steps,
                      "most_common_per_step": {k: v / args.steps for k, v in names.most_common(10)}}, indent=1))


if __name__ == "__main__":
    main()
