"""Build the GPU machine's Warp kernel cache here, on a machine without a GPU.

    python scripts/warp_cuda_cache.py --scene .bench/train_sync_scene.pkl --processed .bench/processed_sync \
        --out .bench/warpcache

A fresh GPU machine spends about 3 minutes of its device time compiling MuJoCo Warp's kernels before the
first step (session 4, on an H100; session 5 got no GPU machine). The kernels are generic code: this script steps the
task's environment on the ``mujoco_warp`` backend with Warp's CPU device, which registers every module an
environment step uses, then compiles each of them ahead of time (``warp.compile_aot_module``) for the
GPU's architecture, as PTX and as CUBIN (Warp picks PTX when the driver is at least as new as its CUDA
toolkit, CUBIN otherwise), into a kernel cache folder laid out as Warp's own. It writes that folder as
``<out>.txz.part*`` files of at most 15 MB (a device call carries 64 MiB and returns 16-MB files);
``benchmarks/gpu_*.sh`` unpack them into ``~/.cache/warp`` before the first run. A module whose hash
differs on the GPU (code chosen by device at kernel creation) is not found there and is compiled as
before: the cache can only save time.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def step_env(scene: str, processed: str, task: str, steps: int) -> None:
    """A few environment steps on mujoco_warp (Warp CPU): registers the modules a step uses."""
    import torch
    from hydra import compose, initialize_config_dir

    from demobot import plugin_loader
    from demobot.app import CONF_DIR
    from demobot.envs.build import make_env

    plugin_loader.load_builtin()
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=[f"+task={task}", "sim=mujoco_warp", "device=cpu", f"scene_file={scene}"])
    env = make_env(cfg, 2, processed)
    td = env.reset()
    for _ in range(steps):
        td["action"] = torch.zeros(env.n, env.nu)
        _, td = env.step_and_maybe_reset(td)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scene", required=True, help="Scene.save file of the task's scene (as the GPU run uses)")
    ap.add_argument("--processed", required=True, help="processed-demo folder (as the GPU run uses)")
    ap.add_argument("--task", default="sync")
    ap.add_argument("--arch", type=int, default=90, help="compute capability of the GPU (H100, H200: 90)")
    ap.add_argument("--steps", type=int, default=3)
    ap.add_argument("--out", required=True, help="writes <out>/ (the cache) and <out>.txz.part*")
    args = ap.parse_args(argv)

    import warp as wp

    out = Path(args.out).resolve()
    if out.exists() and any(out.iterdir()):
        sys.exit(f"warp_cuda_cache: {out} is not empty; remove it first")
    wp.config.kernel_cache_dir = str(out)  # the CPU builds of this run land there too, next to the CUDA ones
    wp.init()
    t0 = time.perf_counter()
    step_env(args.scene, args.processed, args.task, args.steps)
    from demobot.sim.warp_cache import compile_for_gpu, loaded_modules

    modules = loaded_modules()
    done, failed = compile_for_gpu(modules, args.arch)
    print(f"compiled {done} of {len(modules)} modules for sm_{args.arch} (PTX + CUBIN) in "
          f"{time.perf_counter() - t0:.0f} s; {len(failed)} left to the GPU")
    for f in failed[:10]:
        print("  not compiled:", f)
    parts = f"{out}.txz.part"
    for old in out.parent.glob(out.name + ".txz.part*"):
        old.unlink()
    common = Path(__file__).resolve().parents[1] / "benchmarks" / "gpu_common.sh"
    subprocess.run(["bash", "-c", f'source "{common}" && pack_warp_cache "$0" "$1"', str(out), parts], check=True)
    sizes = [p.stat().st_size for p in sorted(out.parent.glob(out.name + ".txz.part*"))]
    print(f"wrote {len(sizes)} part(s), {sum(sizes) / 2**20:.1f} MiB: {parts}*")


if __name__ == "__main__":
    main()
