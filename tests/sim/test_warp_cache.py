"""Warp kernels compiled for the GPU on this GPU-less machine land where Warp's kernel cache keeps them."""
import warp as wp

from demobot.sim.warp_cache import compile_for_gpu, loaded_modules


@wp.kernel
def _double(a: wp.array(dtype=float)):
    a[wp.tid()] = a[wp.tid()] * 2.0


def test_a_module_compiles_for_sm90_as_ptx_and_cubin_without_a_gpu(tmp_path):
    wp.init()
    old = wp.config.kernel_cache_dir
    module = _double.module
    try:
        wp.config.kernel_cache_dir = str(tmp_path)
        wp._src.build.init_kernel_cache(str(tmp_path))
        done, failed = compile_for_gpu([module], arch=90)
    finally:
        wp.config.kernel_cache_dir = old
        wp._src.build.init_kernel_cache(old)
    assert (done, failed) == (1, [])
    names = {p.name for p in tmp_path.rglob("*") if p.is_file()}
    assert any(n.endswith(".sm90.ptx") for n in names) and any(n.endswith(".sm90.cubin") for n in names)
    assert module in loaded_modules()
