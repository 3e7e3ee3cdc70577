import pickle
import sys
import types

import numpy as np
import pytest
import torch
from scipy.spatial.transform import Rotation

from demobot.errors import ConfigError
from demobot.hands import skeleton
from demobot.hands.mano import TIP_VERTICES, MANOModel, OpenSkeleton, axis_angle_to_matrix, build_mano_layer

f64 = dict(dtype=torch.float64)


def test_rodrigues_matches_scipy_and_is_smooth_at_zero():
    aa = torch.randn(50, 3, **f64)
    assert np.abs(axis_angle_to_matrix(aa).numpy() - Rotation.from_rotvec(aa.numpy()).as_matrix()).max() < 1e-12
    z = torch.zeros(1, 3, **f64, requires_grad=True)
    axis_angle_to_matrix(z).sum().backward()
    assert torch.isfinite(z.grad).all()


def test_open_skeleton_rest_pose_has_the_published_bone_lengths():
    layer = OpenSkeleton("right")
    kp = layer(torch.zeros(1, 45, **f64), torch.zeros(1, 10, **f64), torch.eye(3, **f64)[None], torch.zeros(1, 3, **f64))[0]
    # OpenPose order: index MCP..tip are keypoints 5..8
    index = torch.linalg.norm(kp[6:9] - kp[5:8], dim=1).numpy()
    assert index == pytest.approx(np.array([0.265, 0.143, 0.097]) * skeleton.HAND_LENGTH, abs=1e-9)
    assert float(kp[12, 0]) == pytest.approx(max(float(kp[i, 0]) for i in range(21)))  # middle tip is longest


def test_flexion_curls_fingers_to_the_palm_and_global_pose_applies():
    layer = OpenSkeleton("right")
    theta = torch.zeros(1, 45, **f64)
    theta[0, 0:3] = torch.tensor([0, np.pi / 2, 0])  # joint 1 = index MCP, +90 deg about y
    R = torch.as_tensor(Rotation.from_euler("z", 30, degrees=True).as_matrix())[None]
    t = torch.tensor([[0.1, 0.2, 0.3]], **f64)
    kp = layer(theta, torch.zeros(1, 10, **f64), R, t)[0]
    local = (kp - t) @ R[0]
    # the whole index finger (proximal + middle + distal) now points into the palm (-z)
    assert float(local[8, 2]) == pytest.approx(-(0.265 + 0.143 + 0.097) * skeleton.HAND_LENGTH, abs=1e-9)
    assert torch.allclose(kp[0], t[0])


def _fake_mano_file(path, chumpy: bool):
    """A MANO-format model whose mesh is the open skeleton's joints and tips, rigidly skinned."""
    J, tips = skeleton.rest_skeleton()
    V = np.zeros((778, 3))
    V[:16] = J
    W = np.zeros((778, 16))
    W[np.arange(16), np.arange(16)] = 1
    W[16:, 0] = 1
    for k, v in enumerate(TIP_VERTICES):
        V[v] = tips[k]
        W[v] = 0
        W[v, skeleton.TIP_PARENT[k]] = 1
    Jreg = np.zeros((16, 778))
    Jreg[np.arange(16), np.arange(16)] = 1
    data = {"v_template": V, "shapedirs": np.zeros((778, 3, 10)), "posedirs": np.zeros((778, 3, 135)),
            "J_regressor": Jreg, "weights": W, "kintree_table": np.stack([np.r_[4294967295, skeleton.PARENTS[1:]],
                                                                          np.arange(16)]),
            "hands_components": np.eye(45), "hands_mean": np.zeros(45)}
    if chumpy:  # MANO's own files pickle chumpy arrays; write one with a stand-in 'chumpy' module
        mod = types.ModuleType("chumpy.ch")

        class Ch:
            def __init__(self, x):
                self.x = x

        Ch.__module__ = "chumpy.ch"
        Ch.__qualname__ = "Ch"
        mod.Ch = Ch
        sys.modules["chumpy"], sys.modules["chumpy.ch"] = types.ModuleType("chumpy"), mod
        try:
            data["v_template"] = Ch(V)
            path.write_bytes(pickle.dumps(data))
        finally:
            del sys.modules["chumpy"], sys.modules["chumpy.ch"]
    else:
        path.write_bytes(pickle.dumps(data))


@pytest.mark.parametrize("chumpy", [False, True])
def test_mano_file_skinning_matches_the_kinematic_chain(tmp_path, chumpy):
    path = tmp_path / "MANO_RIGHT.pkl"
    _fake_mano_file(path, chumpy)
    mano, ref = build_mano_layer("right", str(tmp_path)), OpenSkeleton("right")
    assert mano.kind == "mano" and ref.kind == "open_skeleton"
    g = torch.Generator().manual_seed(0)
    theta = 0.4 * torch.randn(3, 45, generator=g, **f64)
    R = torch.as_tensor(Rotation.random(3, random_state=0).as_matrix())
    t = torch.randn(3, 3, generator=g, **f64)
    beta = torch.zeros(3, 10, **f64)
    assert torch.allclose(mano(theta, beta, R, t), ref(theta, beta, R, t), atol=1e-10)


def test_missing_or_broken_mano_files_are_named(tmp_path):
    with pytest.raises(ConfigError, match="MANO_LEFT.pkl not found"):
        build_mano_layer("left", str(tmp_path))
    (tmp_path / "MANO_LEFT.pkl").write_bytes(pickle.dumps({"v_template": np.zeros((3, 3))}))
    with pytest.raises(ConfigError, match="missing fields"):
        MANOModel(tmp_path / "MANO_LEFT.pkl")
