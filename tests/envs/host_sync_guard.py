"""Fail on every torch call that makes the host wait for the device, while the guard is on.

On CUDA these wait for the GPU and a CUDA graph cannot hold them: a tensor's truth value, ``item``,
``float``/``int``, ``tolist``, ``nonzero``, ``cpu``/``numpy``, and indexing with a bool mask (its
result's size is known only on the device). Also tensors made from Python or numpy data
(``torch.tensor``, ``torch.as_tensor`` of a non-tensor, ``torch.from_numpy``): on a GPU each is a
host-to-device copy, which a CUDA graph capture refuses. ``torch.cuda.set_sync_debug_mode`` finds the
syncs only on a GPU; this guard finds them on the CPU, in the code paths CI runs. The simulator's own
methods are exempt (CPU MuJoCo lives in numpy; MuJoCo Warp's are kernel launches).
"""
from __future__ import annotations

import contextlib
import functools

import torch

_SYNCING = ("__bool__", "item", "__float__", "__int__", "__index__", "tolist", "nonzero", "cpu", "numpy")
_SIM_METHODS = ("get", "set", "forward", "forward_kinematics", "reset", "nan", "overflow", "clear_overflow", "contact_count",
                "_bad_counts", "snapshot")


class HostSync(AssertionError):
    pass


class _State:
    on = False


def _guarded(name, original):
    @functools.wraps(original)
    def wrapper(self, *args, **kwargs):
        if _State.on:
            raise HostSync(f"Tensor.{name} in the guarded code waits for the device")
        return original(self, *args, **kwargs)
    return wrapper


def _is_bool_index(index) -> bool:
    items = index if isinstance(index, tuple) else (index,)
    return any(isinstance(i, torch.Tensor) and i.dtype == torch.bool for i in items)


def _index_guard(name, original):
    @functools.wraps(original)
    def wrapper(self, index, *args):
        if _State.on and _is_bool_index(index):
            raise HostSync(f"Tensor.{name} with a bool mask in the guarded code waits for the device")
        return original(self, index, *args)
    return wrapper


@contextlib.contextmanager
def paused():
    was, _State.on = _State.on, False
    try:
        yield
    finally:
        _State.on = was


def _exempt(method):
    @functools.wraps(method)
    def wrapper(*args, **kwargs):
        with paused():
            return method(*args, **kwargs)
    return wrapper


def _from_host_guard(name, original):
    @functools.wraps(original)
    def wrapper(data, *args, **kwargs):
        if _State.on and not (name == "as_tensor" and isinstance(data, torch.Tensor)):
            raise HostSync(f"torch.{name} of host data in the guarded code is a host-to-device copy on a GPU")
        return original(data, *args, **kwargs)
    return wrapper


_FROM_HOST = ("tensor", "as_tensor", "from_numpy")


@contextlib.contextmanager
def forbid_host_sync(sim):
    """Raise :class:`HostSync` on a host-syncing torch call made outside ``sim``'s own methods."""
    saved = {n: getattr(torch.Tensor, n) for n in _SYNCING + ("__getitem__", "__setitem__")}
    saved_fns = {n: getattr(torch, n) for n in _FROM_HOST}
    sim_saved = {n: getattr(sim, n) for n in _SIM_METHODS if hasattr(sim, n)}
    try:
        for n in _FROM_HOST:
            setattr(torch, n, _from_host_guard(n, saved_fns[n]))
        for n in _SYNCING:
            setattr(torch.Tensor, n, _guarded(n, saved[n]))
        for n in ("__getitem__", "__setitem__"):
            setattr(torch.Tensor, n, _index_guard(n, saved[n]))
        for n, m in sim_saved.items():
            setattr(sim, n, _exempt(m))
        _State.on = True
        yield
    finally:
        _State.on = False
        for n, m in saved.items():
            setattr(torch.Tensor, n, m)
        for n, m in saved_fns.items():
            setattr(torch, n, m)
        for n in sim_saved:
            delattr(sim, n)  # back to the class's method
