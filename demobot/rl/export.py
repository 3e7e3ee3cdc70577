"""Export a trained policy's mean action for deployment: TorchScript, ONNX and a JSON description.

The exported function is ``action = f(obs)`` on raw observations ``[B, obs_dim]`` float32; the
observation normaliser is inside it, so a robot-side runtime needs no DemoBot code. Each file is
checked against the eager module before the folder appears (it is built with ``atomic_dir``).
ONNX uses PyTorch's default exporter (``dynamo=True``, which needs ``onnxscript`` and ``onnx``);
where that is missing or fails, the legacy TorchScript-based exporter; where both fail, no ONNX file.
"""
from __future__ import annotations

import contextlib
import copy
import logging
import warnings
from pathlib import Path

import torch
from torch import nn

from demobot.errors import DemoBotError
from demobot.utils.io import atomic_dir, write_json

INPUT, OUTPUT = "obs", "action"
TOLERANCE = 1e-5
_CHECK_BATCHES = (1, 7, 64)  # 1 and odd sizes catch a batch size baked in at trace time


class ExportError(DemoBotError):
    """An exported policy does not reproduce the eager one."""


class _ObsToAction(nn.Module):
    """Fixes the exported signature to one tensor in (named ``obs``), one tensor out."""

    def __init__(self, mean_module: nn.Module):
        super().__init__()
        self.policy = mean_module

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.policy(obs)


def export_policy(mean_module: nn.Module, obs_dim: int, out_dir, meta: dict) -> dict:
    """Write ``out_dir/policy.ts``, ``policy.onnx`` and ``policy.json``; return the verification errors.

    ``mean_module`` maps raw observations [B, obs_dim] float32 to the mean action [B, act_dim]; it is
    copied to the CPU in eval mode, so the caller's module (maybe on the GPU, in training) is untouched.
    Returns ``{"torchscript_max_err": float, "onnx_max_err": float | None}`` (None: no ONNX file, or no
    onnxruntime to check it with). Raises ExportError when an export differs from eager by >= 1e-5.
    """
    out_dir = Path(out_dir)
    module = _ObsToAction(copy.deepcopy(mean_module)).cpu().float().eval()
    gen = torch.Generator().manual_seed(0)
    example = torch.randn(4, obs_dim, generator=gen)
    with torch.no_grad():
        act_dim = _act_dim(module(example), obs_dim)
    checks = [3 * torch.randn(b, obs_dim, generator=gen) for b in _CHECK_BATCHES]
    with atomic_dir(out_dir) as tmp:
        ts_err = _check("TorchScript", module, _torchscript(module, example, tmp / "policy.ts"), checks, out_dir)
        exporter = _onnx(module, example, tmp / "policy.onnx")
        onnx_err = None
        if exporter is not None:
            onnx_err = _check("ONNX", module, _onnx_runner(tmp / "policy.onnx"), checks, out_dir)
        errors = {"torchscript_max_err": ts_err, "onnx_max_err": onnx_err}
        write_json(tmp / "policy.json", _description(meta, obs_dim, act_dim, exporter, errors))
        # mkdtemp/mkstemp make owner-only entries; an exported policy is meant to be copied and shared
        tmp.chmod(0o755)
        (tmp / "policy.json").chmod(0o644)
    return errors


def _act_dim(action, obs_dim: int) -> int:
    if not isinstance(action, torch.Tensor) or action.ndim != 2 or action.shape[0] != 4:
        shape = tuple(action.shape) if isinstance(action, torch.Tensor) else type(action).__name__
        raise ExportError(f"export_policy: the mean module must map [B, {obs_dim}] to [B, act_dim], got {shape}")
    return int(action.shape[1])


def _torchscript(module: nn.Module, example: torch.Tensor, path: Path):
    """Trace (not script): tracing takes any module built from tensor ops, the policy's normaliser included."""
    with warnings.catch_warnings(), torch.no_grad():
        # torch.jit is deprecated in favour of torch.export, but TorchScript is still what libtorch (C++) loads
        warnings.simplefilter("ignore", DeprecationWarning)
        traced = torch.jit.trace(module, (example,), check_trace=False)
        traced.save(str(path))
        return torch.jit.load(str(path))


def _onnx(module: nn.Module, example: torch.Tensor, path: Path) -> str | None:
    """Export with a dynamic batch axis; returns which exporter worked, None if none did."""
    failures = []
    for exporter in ("dynamo", "torchscript"):
        try:
            with _quiet_exporter():
                _onnx_export(module, example, path, exporter)
            return exporter
        except Exception as e:  # noqa: BLE001 -- the exporters fail in many ways (missing onnxscript, unsupported op)
            failures.append(f"{exporter}: {type(e).__name__}: {_first_line(e)}")
            path.unlink(missing_ok=True)
    warnings.warn(f"export_policy: no ONNX file written ({'; '.join(failures)})", stacklevel=3)
    return None


def _first_line(e: BaseException) -> str:
    return (str(e).strip().splitlines() or [""])[0][:200]


def _onnx_export(module: nn.Module, example: torch.Tensor, path: Path, exporter: str) -> None:
    common = {"input_names": [INPUT], "output_names": [OUTPUT]}
    if exporter == "dynamo":
        batch = torch.export.Dim("batch", min=1)
        # external_data=False: one self-contained file, not policy.onnx + policy.onnx.data
        torch.onnx.export(module, (example,), str(path), dynamo=True, dynamic_shapes=({0: batch},),
                          external_data=False, verbose=False, **common)
    else:
        torch.onnx.export(module, (example,), str(path), dynamo=False, dynamic_axes={INPUT: {0: "batch"}},
                          **common)


@contextlib.contextmanager
def _quiet_exporter():
    """The exporters log about optional torchvision ops and warn about deprecations; none of it is ours."""
    logger = logging.getLogger("torch.onnx")
    level = logger.level
    logger.setLevel(logging.ERROR)
    try:
        with warnings.catch_warnings(), torch.no_grad():
            warnings.simplefilter("ignore")
            yield
    finally:
        logger.setLevel(level)


def _onnx_runner(path: Path):
    """A callable running the ONNX file with onnxruntime, or None where onnxruntime is not installed."""
    try:
        import onnxruntime as ort
    except ImportError:
        warnings.warn(f"export_policy: onnxruntime not installed, {path.name} is not verified", stacklevel=3)
        return None
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    return lambda obs: torch.from_numpy(session.run([OUTPUT], {INPUT: obs.numpy()})[0])


def _check(what: str, module: nn.Module, runner, inputs: list[torch.Tensor], out_dir: Path) -> float | None:
    """The largest |exported - eager| over ``inputs``; ExportError past the tolerance."""
    if runner is None:
        return None
    err = 0.0
    with torch.no_grad():
        for obs in inputs:
            err = max(err, float((runner(obs) - module(obs)).abs().max()))
    if not err < TOLERANCE:
        raise ExportError(f"export_policy({out_dir}): {what} differs from eager by {err:.3g} (limit {TOLERANCE})")
    return err


def _description(meta: dict, obs_dim: int, act_dim: int, exporter: str | None, errors: dict) -> dict:
    onnx_file = "policy.onnx" if exporter else None
    return {
        **meta,
        "obs_dim": obs_dim,
        "act_dim": act_dim,
        "dtype": "float32",
        "input_names": [INPUT],
        "output_names": [OUTPUT],
        "inputs": {INPUT: ["batch", obs_dim]},
        "outputs": {OUTPUT: ["batch", act_dim]},
        "files": {"torchscript": "policy.ts", "onnx": onnx_file},
        "onnx_exporter": exporter,
        "torch_version": torch.__version__,
        "verification": {**errors, "tolerance": TOLERANCE},
        "usage": {
            "about": "raw (unnormalised) observations in, mean action out; the normaliser is inside",
            "torchscript": "action = torch.jit.load('policy.ts')(obs)  # obs: float32 tensor [B, obs_dim]",
            "onnx": "action = onnxruntime.InferenceSession('policy.onnx').run(['action'], {'obs': obs})[0]"
                    "  # obs: float32 numpy [B, obs_dim]",
        },
    }
