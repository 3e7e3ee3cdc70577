import json

import numpy as np
import pytest
import torch
from torch import nn

from demobot.rl import export
from demobot.rl.export import ExportError, export_policy

OBS, ACT = 9, 4


class Normalise(nn.Module):
    """Like the policy's observation normaliser: fixed mean/std buffers, clipped."""

    def __init__(self, dim):
        super().__init__()
        self.register_buffer("mean", torch.linspace(-1, 2, dim))
        self.register_buffer("std", torch.linspace(0.5, 3, dim))

    def forward(self, obs):
        return ((obs - self.mean) / self.std).clamp(-5, 5)


def _policy():
    torch.manual_seed(0)
    return nn.Sequential(Normalise(OBS), nn.Linear(OBS, 32), nn.ELU(), nn.Linear(32, ACT), nn.Tanh())


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    out = tmp_path_factory.mktemp("exp") / "policy"
    policy = _policy().train()
    errors = export_policy(policy, OBS, out, {"task": "sync", "iteration": 40})
    assert policy.training  # the caller's module is left as it was
    return out, errors, policy


def test_writes_three_files_and_verifies(exported):
    out, errors, _ = exported
    assert sorted(p.name for p in out.iterdir()) == ["policy.json", "policy.onnx", "policy.ts"]
    assert errors["torchscript_max_err"] < 1e-5
    assert errors["onnx_max_err"] is not None and errors["onnx_max_err"] < 1e-5
    desc = json.loads((out / "policy.json").read_text())
    assert desc["task"] == "sync" and desc["iteration"] == 40
    assert (desc["obs_dim"], desc["act_dim"]) == (OBS, ACT)
    assert desc["input_names"] == ["obs"] and desc["output_names"] == ["action"]
    assert desc["onnx_exporter"] == "dynamo" and "torch.jit.load" in desc["usage"]["torchscript"]
    assert not list(out.parent.glob(".policy.*"))  # no temporary folder left behind


@pytest.mark.filterwarnings("ignore:`torch.jit.load` is deprecated:DeprecationWarning")
def test_exports_run_on_any_batch_size(exported):
    out, _, policy = exported
    obs = 2 * torch.randn(33, OBS)
    with torch.no_grad():
        eager = policy.eval()(obs)
    ts = torch.jit.load(str(out / "policy.ts"))
    assert torch.allclose(ts(obs), eager, atol=1e-6)
    ort = pytest.importorskip("onnxruntime")
    session = ort.InferenceSession(str(out / "policy.onnx"), providers=["CPUExecutionProvider"])
    (action,) = session.run(["action"], {"obs": obs.numpy()})
    np.testing.assert_allclose(action, eager.numpy(), atol=1e-6)


def test_legacy_onnx_exporter_is_the_fallback(tmp_path, monkeypatch):
    real = export._onnx_export

    def no_dynamo(module, example, path, exporter):
        if exporter == "dynamo":
            raise ImportError("No module named 'onnxscript'")
        real(module, example, path, exporter)

    monkeypatch.setattr(export, "_onnx_export", no_dynamo)
    errors = export_policy(_policy(), OBS, tmp_path / "p", {})
    assert errors["onnx_max_err"] < 1e-5
    assert json.loads((tmp_path / "p" / "policy.json").read_text())["onnx_exporter"] == "torchscript"


def test_mismatch_raises_and_leaves_no_folder(tmp_path, monkeypatch):
    monkeypatch.setattr(export, "TOLERANCE", -1.0)  # nothing can pass
    monkeypatch.setattr(export, "_onnx", lambda *a: None)  # keep the failing case fast
    with pytest.raises(ExportError, match="TorchScript differs"):
        export_policy(_policy(), OBS, tmp_path / "p", {})
    assert list(tmp_path.iterdir()) == []


def test_wrong_output_shape_is_an_export_error(tmp_path):
    with pytest.raises(ExportError, match=r"\[B, act_dim\]"):
        export_policy(nn.Flatten(0), OBS, tmp_path / "p", {})
