import pytest

from demobot.rl.lr_schedule import adaptive_kl_lr


def test_kl_too_large_shrinks():
    assert adaptive_kl_lr(1e-3, kl=0.02, desired_kl=0.008) == pytest.approx(1e-3 / 1.5)


def test_kl_too_small_grows():
    assert adaptive_kl_lr(1e-3, kl=0.001, desired_kl=0.008) == pytest.approx(1.5e-3)


def test_kl_in_band_or_zero_keeps():
    assert adaptive_kl_lr(1e-3, kl=0.008, desired_kl=0.008) == 1e-3
    assert adaptive_kl_lr(1e-3, kl=0.016, desired_kl=0.008) == 1e-3  # exactly 2x desired: not above
    assert adaptive_kl_lr(1e-3, kl=0.004, desired_kl=0.008) == 1e-3  # exactly desired / 2: not below
    assert adaptive_kl_lr(1e-3, kl=0.0, desired_kl=0.008) == 1e-3


def test_bounds():
    assert adaptive_kl_lr(1.2e-5, kl=1.0, desired_kl=0.008) == 1e-5
    assert adaptive_kl_lr(9e-3, kl=1e-6, desired_kl=0.008) == 1e-2
    assert adaptive_kl_lr(1e-3, kl=1.0, desired_kl=0.008, factor=2.0, min_lr=6e-4) == 6e-4


def test_device_rule_follows_the_float_rule_exactly():
    import torch

    from demobot.rl.lr_schedule import adaptive_kl_lr_

    desired = 0.008
    # both sides of each threshold as float32 KLs (what a minibatch gives), zero, NaN, and both bounds
    kls = [0.0, 1e-9, 0.004, 0.00399, 0.00401, 0.008, 0.016, 0.01599, 0.01601, 1.0, float("nan")]
    for lr0 in (1.2e-5, 1e-5, 5e-4, 9e-3, 1e-2):
        for kl in kls:
            kl32 = torch.tensor(kl, dtype=torch.float32)
            lr = torch.tensor(lr0, dtype=torch.float64)
            out = adaptive_kl_lr_(lr, kl32, desired)
            assert out is lr and lr.shape == ()
            assert float(lr) == adaptive_kl_lr(lr0, kl32.item(), desired), (lr0, kl)
