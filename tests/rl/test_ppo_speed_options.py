"""``ppo.fused_adam`` and ``ppo.matmul_precision``, the two levers left on a graphed update's GPU time
(session 11: 60 % fp32 matrix products, 15 % Adam). Each may round differently from the default, never
learn differently; a checkpoint keeps the loading run's choice, whatever run saved it."""
import pytest
import torch

from demobot.rl.ppo import PPOConfig
from tests.rl.test_ppo_graph_path import assert_same, make, train


def test_fused_adam_takes_the_default_adams_steps():
    a, b = make(), make(fused_adam=True)
    assert b.optimizer.param_groups[0]["fused"] is True and a.optimizer.param_groups[0]["fused"] is None
    sa, sb = train(a, 2), train(b, 2)
    assert_same(a, b, sa, sb, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("cuda_graph", [False, True])
def test_a_checkpoint_keeps_the_loading_runs_adam(cuda_graph):
    plain, fused = make(cuda_graph=cuda_graph), make(fused_adam=True, cuda_graph=cuda_graph)
    train(plain, 1)
    train(fused, 1)
    fused.load_state_dict(plain.state_dict())
    plain.load_state_dict(fused.state_dict())
    assert fused.optimizer.param_groups[0]["fused"] is True
    assert plain.optimizer.param_groups[0]["fused"] is None
    train(fused, 1, first=1)  # and the loaded state steps on
    train(plain, 1, first=1)


def test_matmul_precision_is_set_for_the_process_and_checked():
    before = torch.get_float32_matmul_precision()
    try:
        make(matmul_precision="high")
        assert torch.get_float32_matmul_precision() == "high"
        make()  # None leaves it as it is
        assert torch.get_float32_matmul_precision() == "high"
        with pytest.raises(ValueError, match="ppo.matmul_precision"):
            make(matmul_precision="fast")
    finally:
        torch.set_float32_matmul_precision(before)


@pytest.mark.skipif(not torch.cuda.is_available(), reason="CUDA graph capture needs a GPU")
def test_the_captured_step_with_a_fused_adam_matches_the_default_path_on_the_gpu():
    from tests.rl.test_ppo_graph_path import GPU_TOL

    a, b = make(device="cuda"), make(device="cuda", cuda_graph=True, fused_adam=True)
    sa, sb = train(a, 2), train(b, 2)
    assert b._capture and b._graph is not None  # captured, not fallen back
    assert_same(a, b, sa, sb, **GPU_TOL)


def test_the_benchmarks_fast_settings_compose_as_overrides():
    """train_throughput passes GPU_FAST to Hydra, ppo_update_profile to PPOConfig: one definition for both."""
    from omegaconf import OmegaConf

    from demobot.rl.ppo import GPU_FAST, as_overrides

    overrides = as_overrides(GPU_FAST)
    assert overrides == ["ppo.cuda_graph=true", "ppo.fused_adam=true", "ppo.matmul_precision=high"]
    parsed = OmegaConf.from_dotlist(overrides).ppo
    assert PPOConfig(**parsed) == PPOConfig(**GPU_FAST)
