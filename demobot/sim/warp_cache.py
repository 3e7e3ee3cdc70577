"""Warp's CUDA kernels compiled ahead of time, on a machine without a GPU (scripts/warp_cuda_cache.py).

Warp ships NVRTC, so ``warp.compile_aot_module`` can build a module for a given compute capability with
no device present. Built into a kernel cache folder (``warp.config.kernel_cache_dir``), the files sit where
Warp on the GPU machine looks for them; a module whose hash differs there is compiled as usual.
"""
from __future__ import annotations


def compile_for_gpu(modules, arch: int = 90) -> tuple[int, list[str]]:
    """Compile each Warp module for ``sm_<arch>`` as PTX and as CUBIN into the current kernel cache.

    Both, because Warp on the GPU loads PTX when the driver is at least as new as its CUDA toolkit and
    CUBIN otherwise. Returns (modules compiled, "name: error" for those that could not be, e.g. a module
    of generic kernels without overloads, which the GPU then compiles itself)."""
    import warp as wp

    done, failed = 0, []
    for m in modules:
        try:
            wp.compile_aot_module(m, arch=arch, use_ptx=True)
            wp.compile_aot_module(m, arch=arch, use_ptx=False)
            done += 1
        except Exception as e:  # noqa: BLE001 - any failure leaves that module to the GPU, as without a cache
            failed.append(f"{m.name}: {type(e).__name__}: {e}"[:200])
    return done, failed


def loaded_modules() -> list:
    """Every Warp module registered in this process that has kernels (after the code that uses them ran)."""
    from warp._src.context import user_modules

    return [m for m in user_modules.values() if m.kernels]
