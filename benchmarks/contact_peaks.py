"""Peak contacts and constraint rows per world and segment, from the env as training runs it (CPU MuJoCo):
what mujoco_warp's ``nconmax`` (contacts per world, pooled over worlds) and ``njmax`` (constraint rows per
world, a hard limit) must hold.

    python benchmarks/contact_peaks.py --task sync --scene .bench/train_sync_scene.pkl \
        --processed .bench/processed_sync [--checkpoint <ckpt.pt>] [--out results/]

The residual is the checkpoint's policy (its mean), or Gaussian noise of ``--noise`` rad around the prior.
``--delta-reach`` (default 0.2 m) lets episodes of an untrained policy go on past the reach segment, so the
hands close on the objects (the lift segment's contacts); pass 0.01 for the task's own.

``--time-steps K`` also times the physics from the states each segment reaches: for up to 4 worlds per segment,
the state at its first control step in that segment, copied and stepped K times by one thread of CPU MuJoCo
(steps/s per segment, beside the home pose's): whether a contact-rich state (hands closed on the objects) costs
the solver more than the home pose that `sim_throughput.py` steps from.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import torch  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--task", default="sync")
    ap.add_argument("--scene", required=True, help="scene file written by Scene.save")
    ap.add_argument("--processed", required=True, help="processed-demo folder of the task")
    ap.add_argument("--checkpoint", default=None, help="a training checkpoint; else noise around the prior")
    ap.add_argument("--worlds", type=int, default=16)
    ap.add_argument("--steps", type=int, default=700)
    ap.add_argument("--noise", type=float, default=0.05)
    ap.add_argument("--delta-reach", type=float, default=0.2)
    ap.add_argument("--out", default=None)
    ap.add_argument("--time-steps", type=int, default=0, help="time K physics steps from each segment's states")
    args = ap.parse_args()

    from hydra import compose, initialize_config_dir

    from demobot import plugin_loader
    from demobot.app import CONF_DIR
    from demobot.envs.build import make_env

    plugin_loader.load_builtin()
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["sim=mujoco", f"+task={args.task}", f"scene_file={args.scene}",
                                           "env.topple_drop=null", f"env.delta_reach={args.delta_reach}",
                                           "env.delta_reach_rot=null"])  # past the reach whatever the hand's turn
    env = make_env(cfg, args.worlds, args.processed)
    if args.checkpoint:
        from demobot.rl.checkpoint import load_checkpoint
        from demobot.rl.ppo import PPO
        from demobot.rl.trainer import ppo_config

        ppo = PPO(env.obs_dim, env.nu, ppo_config(cfg), env.device)
        ppo.load_state_dict(load_checkpoint(args.checkpoint)["ppo"])
        policy = ppo.act_inference
    else:
        gen = torch.Generator().manual_seed(0)
        policy = lambda obs: args.noise * torch.randn(obs.shape[0], env.nu, generator=gen)  # noqa: E731
    td = env.reset()
    peaks: dict[int, dict] = {}
    states: dict[int, list] = {-1: [_copy(env.sim.model, env.sim.datas[0])]}  # -1: the home pose, after the reset
    for _ in range(args.steps):
        seg = env.seg.clone()
        td["action"] = policy(td["observation"])
        _, td = env.step_and_maybe_reset(td)
        for i, d in enumerate(env.sim.datas):
            if args.time_steps and int(env.seg[i]) != int(seg[i]) and len(states.setdefault(int(env.seg[i]), [])) < 4:
                states[int(env.seg[i])].append(_copy(env.sim.model, d))
            p = peaks.setdefault(int(seg[i]), {"ncon": 0, "nefc": 0, "steps": 0})
            p["ncon"], p["nefc"] = max(p["ncon"], int(d.ncon)), max(p["nefc"], int(d.nefc))
            p["steps"] += 1
    labels = [s.label for s in env.task.segments]
    rows = {labels[s]: v for s, v in sorted(peaks.items())}
    result = {"task": args.task, "worlds": args.worlds, "steps": args.steps, "policy": args.checkpoint or
              f"noise {args.noise} rad", "delta_reach": args.delta_reach, "cone": int(env.sim.model.opt.cone),
              "peaks_per_segment": rows, "max_ncon": max(v["ncon"] for v in rows.values()),
              "max_nefc": max(v["nefc"] for v in rows.values())}
    if args.time_steps:
        names = {-1: "home pose", **dict(enumerate(labels))}
        result["cpu_one_thread_steps_per_s"] = {names[k]: _time(env.sim.model, v, args.time_steps)
                                                for k, v in sorted(states.items()) if v}
    print(json.dumps(result, indent=2))
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        (Path(args.out) / f"contact_peaks_{args.task}.json").write_text(json.dumps(result, indent=2))


def _copy(model, data):
    import mujoco

    out = mujoco.MjData(model)
    mujoco.mj_copyData(out, model, data)
    return out


def _time(model, datas: list, steps: int) -> dict:
    """Steps/s of one CPU thread from copies of these states (controls held), with their contacts and rows."""
    import time

    import mujoco

    rates, ncon, nefc = [], [], []
    for d in datas:
        run = _copy(model, d)
        ncon.append(int(run.ncon))
        nefc.append(int(run.nefc))
        t0 = time.perf_counter()
        for _ in range(steps):
            mujoco.mj_step(model, run)
        rates.append(steps / (time.perf_counter() - t0))
    return {"steps_per_s": round(sum(rates) / len(rates)), "states": len(datas), "ncon_at_start": ncon,
            "nefc_at_start": nefc}


if __name__ == "__main__":
    main()
