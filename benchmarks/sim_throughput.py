"""Physics throughput of the sim backends on a task's scene, as a ratio to one CPU MuJoCo thread.

    python benchmarks/sim_throughput.py --task sync --worlds 1024,4096,8192,16384 --out results/

Measures, in one run on one machine: single-thread CPU MuJoCo (the baseline: one MjData, mj_step in
a loop); the ``mujoco`` backend on every core; the ``mujoco_warp`` backend at each world count (CUDA
graph of ``--substeps`` steps on a GPU); and, at the best world count, mujoco_warp with the ideal PD
actuator evaluated in torch before every substep (what an environment step does). On a machine
without the URDF assets, pass a scene file written here with ``--export-scene``.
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

import mujoco  # noqa: E402
import torch  # noqa: E402

from demobot.scene.scene import Scene  # noqa: E402


def load_scene(args) -> Scene:
    if args.scene:
        return Scene.load(args.scene)
    from omegaconf import OmegaConf

    from demobot import plugin_loader
    from demobot.scene.builder import build_scene
    from demobot.tasks.registry import TASK

    plugin_loader.load_builtin()
    conf = Path(__file__).resolve().parents[1] / "conf" / "task" / f"{args.task}.yaml"
    # --set: the task file's fields overridden as Hydra's +task.<key>=<value> would (e.g. physics.object_solref)
    merged = OmegaConf.merge(OmegaConf.load(conf), OmegaConf.from_dotlist(list(args.set)))
    task = TASK.build(OmegaConf.to_container(merged, resolve=True))
    return build_scene(task.scene_config(visual=False))


def sync(device):
    if device.type == "cuda":
        torch.cuda.synchronize()


# What the CPU measurements are timed with. "process" counts only this process's CPU time: on a shared
# CPU machine (other jobs on the same cores) it keeps their load out of the steps/s; a GPU needs "wall".
CLOCK = {"wall": time.perf_counter, "process": time.process_time}
clock = CLOCK["wall"]


def cpu_single_thread(scene: Scene, seconds: float) -> float:
    m = scene.model
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    for _ in range(50):
        mujoco.mj_step(m, d)
    n, t0 = 0, clock()
    while clock() - t0 < seconds:
        for _ in range(100):
            mujoco.mj_step(m, d)
        n += 100
    return n / (clock() - t0)


def timed_steps(sim, substeps: int, seconds: float, control=None) -> tuple[float, int]:
    sim.step(substeps, control)  # warm-up: compiles kernels and captures graphs
    sim.step(substeps, control)
    sync(sim.device)
    reps, t0 = 0, clock()
    while True:
        sim.step(substeps, control)
        reps += 1
        if reps % 10 == 0 or sim.device.type == "cpu":
            sync(sim.device)
            if clock() - t0 >= seconds:
                break
    sync(sim.device)
    return sim.num_worlds * substeps * reps / (clock() - t0), reps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="sync")
    ap.add_argument("--scene", help="scene file from --export-scene (no URDF assets needed)")
    ap.add_argument("--export-scene", help="write the task's scene to this file and exit")
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                    help="task file fields to override, e.g. physics.object_solref=[0.01,1]")
    ap.add_argument("--worlds", default="1024,4096,8192,16384")
    ap.add_argument("--backends", default="mujoco,mujoco_warp")
    ap.add_argument("--substeps", type=int, default=10)
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--nconmax", type=int, default=64)
    ap.add_argument("--njmax", type=int, default=256)
    ap.add_argument("--device", default="cuda" if torch.cuda.is_available() else "cpu")
    ap.add_argument("--out", help="folder for sim_throughput.json and .md")
    ap.add_argument("--clock", choices=sorted(CLOCK), default="wall",
                    help="process: CPU time of this process (shared CPU machines; not for --device cuda)")
    args = ap.parse_args()
    global clock
    if args.clock == "process" and (args.device != "cpu" or "mujoco" in args.backends.split(",")):
        # a GPU runs asynchronously, and the thread pool's CPU time is the sum over its threads
        ap.error("--clock process: use it with --device cpu and without the mujoco (thread pool) backend")
    clock = CLOCK[args.clock]

    def save():  # after every measurement, so a run cut short still leaves its rows
        if args.out:
            Path(args.out).mkdir(parents=True, exist_ok=True)
            (Path(args.out) / "sim_throughput.json").write_text(json.dumps(res, indent=2))

    scene = load_scene(args)
    if args.export_scene:
        scene.save(args.export_scene)
        print(f"scene written to {args.export_scene}: nq {scene.model.nq}, nu {scene.model.nu}, ngeom {scene.model.ngeom}")
        return

    from demobot.actuators.ideal_pd import IdealPD
    from demobot.sim.mujoco_cpu import MujocoCPUSim

    m = scene.model
    card = torch.cuda.get_device_name(0) if torch.cuda.is_available() else platform.processor() or "cpu"
    res = {"task": args.task, "nq": m.nq, "nv": m.nv, "nu": m.nu, "ngeom": m.ngeom, "card": card,
           "cpu_cores": os.cpu_count(), "mujoco": mujoco.__version__, "torch": torch.__version__,
           "clock": args.clock, "rows": []}
    base = cpu_single_thread(scene, args.seconds)
    res["cpu_single_thread_steps_per_s"] = base
    print(f"baseline: CPU MuJoCo, 1 thread: {base:,.0f} steps/s", flush=True)
    save()

    if "mujoco" in args.backends.split(","):
        nthread = os.cpu_count() or 1
        sim = MujocoCPUSim(scene, num_worlds=nthread * 4, nthread=nthread)
        sps, _ = timed_steps(sim, args.substeps, args.seconds)
        sim.close()
        res["rows"].append({"backend": "mujoco", "worlds": sim.num_worlds, "threads": nthread, "steps_per_s": sps,
                            "ratio": sps / base})
        print(f"mujoco, {sim.num_worlds} worlds on {nthread} threads: {sps:,.0f} steps/s ({sps / base:.1f}x)", flush=True)

    if "mujoco_warp" in args.backends.split(","):
        from demobot.sim.mujoco_warp import MujocoWarpSim

        best = None
        for w in [int(x) for x in args.worlds.split(",")]:
            t0 = time.perf_counter()
            sim = MujocoWarpSim(scene, num_worlds=w, device=args.device, nconmax=args.nconmax, njmax=args.njmax)
            sim.step(args.substeps)
            sync(sim.device)
            first = time.perf_counter() - t0
            sps, reps = timed_steps(sim, args.substeps, args.seconds)
            row = {"backend": "mujoco_warp", "worlds": w, "steps_per_s": sps, "ratio": sps / base,
                   "first_step_s": first, "contacts_mean": float(sim.contact_count().float().mean()),
                   "overflowed_worlds": int(sim.overflow().sum()), "nan_worlds": int(sim.nan().sum()),
                   # geom pairs the broad phase tests per world and substep (collider choices change it)
                   "broadphase_pairs": int(sim.m.nxn_geom_pair_filtered.shape[0])}
            res["rows"].append(row)
            save()
            print(f"mujoco_warp, {w} worlds: {sps:,.0f} steps/s ({sps / base:.1f}x); first step {first:.1f}s, "
                  f"contacts/world {row['contacts_mean']:.1f}, overflowed {row['overflowed_worlds']}", flush=True)
            if best is None or sps > best[1]:
                best = (w, sps)
            del sim
            torch.cuda.empty_cache() if torch.cuda.is_available() else None
        w = best[0]
        sim = MujocoWarpSim(scene, num_worlds=w, device=args.device, nconmax=args.nconmax, njmax=args.njmax)
        act = IdealPD(scene.info, w, device=str(sim.device))
        qa = torch.as_tensor(scene.info.actuator_qpos_adr, device=sim.device)
        target = sim.home_qpos[qa].expand(w, -1).contiguous()
        sps, _ = timed_steps(sim, args.substeps, args.seconds, control=act.control(target))
        res["rows"].append({"backend": "mujoco_warp+ideal_pd", "worlds": w, "steps_per_s": sps, "ratio": sps / base})
        print(f"mujoco_warp + torch PD each substep, {w} worlds: {sps:,.0f} steps/s ({sps / base:.1f}x)", flush=True)

    lines = [f"Card: {card}; scene `{args.task}` (nq {m.nq}, nu {m.nu}, {m.ngeom} geoms); "
             f"baseline one CPU MuJoCo thread: {base:,.0f} steps/s", "",
             "| backend | worlds | physics steps/s | vs 1 CPU thread |", "|---|---|---|---|"]
    for r in res["rows"]:
        lines.append(f"| {r['backend']} | {r['worlds']:,} | {r['steps_per_s']:,.0f} | {r['ratio']:.1f}x |")
    table = "\n".join(lines)
    print(table)
    save()
    if args.out:
        (Path(args.out) / "sim_throughput.md").write_text(table + "\n")


if __name__ == "__main__":
    main()
