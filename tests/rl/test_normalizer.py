import numpy as np
import torch

from demobot.rl.normalizer import EmpiricalNormalizer


def test_running_stats_match_numpy_over_several_updates():
    rng = np.random.default_rng(0)
    norm = EmpiricalNormalizer(3)
    chunks = [rng.normal(loc=[1.0, -5.0, 100.0], scale=[0.1, 3.0, 20.0], size=(n, 3)) for n in (1, 7, 256, 33)]
    for c in chunks:
        norm.update(torch.as_tensor(c, dtype=torch.float32))
    allx = np.concatenate(chunks).astype(np.float32).astype(np.float64)
    np.testing.assert_allclose(norm.mean.numpy(), allx.mean(0), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(norm.var.numpy(), allx.var(0), rtol=1e-4)
    assert int(norm.count) == len(allx)


def test_forward_inverse_and_leading_dims():
    norm = EmpiricalNormalizer(2, eps=1e-2)
    x = torch.randn(4, 5, 2) * torch.tensor([2.0, 0.5]) + torch.tensor([3.0, -1.0])
    norm.update(x)  # [N, T, F] is flattened to [N*T, F]
    y = norm(x)
    torch.testing.assert_close(y, (x - norm.mean) / torch.sqrt(norm.var + 1e-2))
    torch.testing.assert_close(norm.inverse(y), x)


def test_fresh_normalizer_and_until():
    norm = EmpiricalNormalizer(2, until=10)
    x = torch.ones(3, 2)
    torch.testing.assert_close(norm(x), x / np.sqrt(1.01))
    norm.update(torch.randn(10, 2))
    frozen = norm.state_dict()
    frozen = {k: v.clone() for k, v in frozen.items()}
    norm.update(torch.randn(10, 2) + 50.0)  # past `until`: ignored
    for k, v in norm.state_dict().items():
        torch.testing.assert_close(v, frozen[k])


def test_state_dict_carries_stats_and_exports():
    a = EmpiricalNormalizer(4)
    a.update(torch.randn(64, 4) * 3 + 1)
    assert set(a.state_dict()) == {"mean", "var", "count"}
    b = EmpiricalNormalizer(4)
    b.load_state_dict(a.state_dict())
    x = torch.randn(8, 4)
    torch.testing.assert_close(b(x), a(x))
    exported = torch.export.export(a, (x,))  # plain tensor ops: exports with the policy
    torch.testing.assert_close(exported.module()(x), a(x))


def test_clip_clamps_the_normalised_output_and_z_max_reads_it_before_the_clamp():
    """A state 1,000 standard deviations out (the first feature) reaches the networks at +-clip; z_max says how far
    out it was. The clamp exports with the module, and clip=None is the unclamped map."""
    norm = EmpiricalNormalizer(2, eps=0.0, clip=5.0)
    norm.update(torch.tensor([[-1.0, 0.0], [1.0, 2.0]]))  # mean (0, 1), std (1, 1)
    x = torch.tensor([[1000.0, 1.5], [-3.0, -10.0]])
    torch.testing.assert_close(norm(x), torch.tensor([[5.0, 0.5], [-3.0, -5.0]]))
    assert float(norm.z_max(x)) == 1000.0
    exported = torch.export.export(norm, (x,))
    torch.testing.assert_close(exported.module()(x), norm(x))
    free = EmpiricalNormalizer(2, eps=0.0)
    free.load_state_dict(norm.state_dict())  # the clip is a setting, not a statistic
    torch.testing.assert_close(free(x), torch.tensor([[1000.0, 0.5], [-3.0, -11.0]]))
    import pytest
    with pytest.raises(ValueError, match="clip"):
        EmpiricalNormalizer(2, clip=0.0)
