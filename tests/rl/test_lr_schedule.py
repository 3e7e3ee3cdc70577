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
