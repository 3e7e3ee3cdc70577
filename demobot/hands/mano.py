"""A differentiable, batched MANO layer: (theta, beta, R, t) -> 21 keypoints in OpenPose order.

Two models behind one interface:
- ``MANOModel(path)`` loads the user's own ``MANO_RIGHT.pkl`` / ``MANO_LEFT.pkl`` (never shipped)
  and runs MANO's linear blend skinning; keypoints are its 16 regressed joints plus the fingertip
  vertices 745, 317, 444, 556, 673 (the convention of the MANO-based estimators).
- ``OpenSkeleton(side)`` has the same 16-joint tree and 45-dim pose from published hand bone lengths
  (demobot.hands.skeleton) and no mesh.

``build_mano_layer`` picks the first when a path is configured; ``layer.kind`` says which ran, and
every report records it. Pose: theta [B,45] axis-angle per joint (or [B,ncomps] PCA coefficients with
a MANO file and ``use_pca``), in each joint's rest frame; R [B,3,3] global orientation, t [B,3]:
the wrist (open skeleton) or model origin (MANO) in the output frame.
"""
from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import torch

from demobot.errors import ConfigError
from demobot.hands import skeleton

TIP_VERTICES = (745, 317, 444, 556, 673)  # thumb, index, middle, ring, little


def _skew3(v: torch.Tensor) -> torch.Tensor:
    """[..., 3] -> the cross-product matrices [..., 3, 3] (one stack: cheap to differentiate)."""
    x, y, z = v.unbind(-1)
    o = torch.zeros_like(x)
    return torch.stack([o, -z, y, z, o, -x, -y, x, o], -1).reshape(v.shape[:-1] + (3, 3))


def axis_angle_to_matrix(aa: torch.Tensor) -> torch.Tensor:
    """Rodrigues, batched and differentiable at zero: [..., 3] -> [..., 3, 3]."""
    theta2 = (aa * aa).sum(-1, keepdim=True)
    theta = torch.sqrt(theta2 + 1e-12)
    k = aa / theta
    K = _skew3(k)
    KK = k[..., :, None] * k[..., None, :] - (k * k).sum(-1)[..., None, None] * torch.eye(3, dtype=aa.dtype, device=aa.device)
    s, c = torch.sin(theta)[..., None], torch.cos(theta)[..., None]
    eye = torch.eye(3, dtype=aa.dtype, device=aa.device).expand_as(K)
    small = (theta2 < 1e-10)[..., None]  # first order near zero keeps the gradient finite
    return torch.where(small, eye + _skew3(aa), eye + s * K + (1 - c) * KK)  # K @ K = k k^T - |k|^2 I


def _levels() -> list[tuple[np.ndarray, np.ndarray]]:
    """MANO's tree by depth below the wrist: (joints, their parents) per level, so that every level's
    transforms are one batched product (the tree is 5 fingers of 3 joints: 3 levels instead of 15 joints)."""
    depth = np.zeros(len(skeleton.PARENTS), int)
    for k, p in enumerate(skeleton.PARENTS):
        depth[k] = 0 if p < 0 else depth[p] + 1
    return [(np.flatnonzero(depth == lv), skeleton.PARENTS[depth == lv]) for lv in range(1, depth.max() + 1)]


_LEVELS = _levels()


def _chain_rt(rots: torch.Tensor, J: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Global rotations [B,16,3,3] and positions [B,16,3] of MANO's tree from local rotations [B,16,3,3]
    and rest joints [B,16,3] (joint k's frame: rotation rots[k] about its rest position J[k])."""
    Rg = [None] * 16
    pg = [None] * 16
    Rg[0], pg[0] = rots[:, 0], J[:, 0]
    for idx, par in _LEVELS:
        Rp = torch.stack([Rg[p] for p in par], 1)  # [B,n,3,3]
        pp = torch.stack([pg[p] for p in par], 1)
        R = Rp @ rots[:, idx]
        pos = pp + (Rp @ (J[:, idx] - J[:, par])[..., None])[..., 0]
        for k, j in enumerate(idx):
            Rg[j], pg[j] = R[:, k], pos[:, k]
    return torch.stack(Rg, 1), torch.stack(pg, 1)


def _chain(rots: torch.Tensor, J: torch.Tensor) -> torch.Tensor:
    """Global 4x4 transforms [B,16,4,4] of MANO's tree from local rotations [B,16,3,3] and rest joints [B,16,3]."""
    R, p = _chain_rt(rots, J)
    B = rots.shape[0]
    top = torch.cat([R, p[..., None]], -1)
    bottom = torch.zeros(B, 16, 1, 4, dtype=rots.dtype, device=rots.device)
    bottom[..., 3] = 1
    return torch.cat([top, bottom], -2)


class HandLayer(torch.nn.Module):
    kind = "base"
    side = "right"

    def forward(self, theta, beta, R, t) -> torch.Tensor:
        """21 keypoints [B,21,3] in OpenPose order."""
        raise NotImplementedError


class OpenSkeleton(HandLayer):
    kind = "open_skeleton"

    def __init__(self, side: str = "right"):
        super().__init__()
        self.side = side

    # joints and tips beyond the knuckles (MCP; the thumb's MCP too) stretch with the finger-length factor
    _ANCHOR = np.array([0, 1, 1, 1, 4, 4, 4, 7, 7, 7, 10, 10, 10, 13, 14, 14])  # thumb: from its MCP
    _TIP_ANCHOR = np.array([14, 1, 4, 10, 7])

    def rest(self, beta: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Rest joints [B,16,3] and tips [B,5,3], differentiable in beta[:, :2]."""
        J0, T0 = (torch.as_tensor(a, dtype=beta.dtype, device=beta.device) for a in skeleton.rest_skeleton(side=self.side))
        hl = 1 + 0.1 * beta[:, 0, None, None]
        fs = 1 + 0.05 * beta[:, 1, None, None]
        J = hl * (J0[self._ANCHOR] + fs * (J0 - J0[self._ANCHOR]))
        T = hl * (J0[self._TIP_ANCHOR] + fs * (T0 - J0[self._TIP_ANCHOR]))
        return J, T

    def forward(self, theta, beta, R, t):
        B = theta.shape[0]
        rots = axis_angle_to_matrix(theta.reshape(B, 15, 3))
        eye = torch.eye(3, dtype=theta.dtype, device=theta.device).expand(B, 1, 3, 3)
        rots = torch.cat([eye, rots], 1)
        J, tips = self.rest(beta)
        Rg, joints = _chain_rt(rots, J)
        tp = skeleton.TIP_PARENT
        tip_pos = (Rg[:, tp] @ (tips - J[:, tp])[..., None])[..., 0] + joints[:, tp]
        kp = torch.cat([joints, tip_pos], 1)[:, skeleton.OPENPOSE_FROM_MANO]
        return kp @ R.transpose(1, 2) + t[:, None]


class _ChumpyStub:
    """Unpickles chumpy arrays in MANO files without chumpy: terminal Ch nodes keep their value in 'x'."""

    def __init__(self, *a, **k):
        self.state = {}

    def __setstate__(self, state):
        self.state = state

    def __array__(self, dtype=None, copy=None):
        return np.asarray(self.state.get("x"), dtype=dtype)


class _MANOUnpickler(pickle.Unpickler):
    def find_class(self, module, name):
        if module.startswith("chumpy"):
            return _ChumpyStub
        return super().find_class(module, name)


def _dense(a) -> np.ndarray:
    if hasattr(a, "toarray"):
        return np.asarray(a.toarray(), dtype=np.float64)
    return np.asarray(a, dtype=np.float64)


class MANOModel(HandLayer):
    kind = "mano"

    def __init__(self, path, use_pca: bool = False, ncomps: int = 45):
        super().__init__()
        path = Path(path)
        try:
            with open(path, "rb") as f:
                data = _MANOUnpickler(f, encoding="latin1").load()
        except (OSError, pickle.UnpicklingError, EOFError) as e:
            raise ConfigError(f"MANO model {path}: cannot be read ({e})") from None
        need = ("v_template", "shapedirs", "posedirs", "J_regressor", "weights", "kintree_table")
        missing = [k for k in need if k not in data]
        if missing:
            raise ConfigError(f"MANO model {path}: missing fields {missing}; is it MANO_RIGHT.pkl/MANO_LEFT.pkl?")
        f64 = dict(dtype=torch.float64)
        self.register_buffer("v_template", torch.tensor(_dense(data["v_template"]), **f64))
        self.register_buffer("shapedirs", torch.tensor(_dense(data["shapedirs"]), **f64))
        self.register_buffer("posedirs", torch.tensor(_dense(data["posedirs"]), **f64))
        self.register_buffer("J_regressor", torch.tensor(_dense(data["J_regressor"]), **f64))
        self.register_buffer("weights", torch.tensor(_dense(data["weights"]), **f64))
        parents = _dense(data["kintree_table"])[0].astype(int)
        if not np.array_equal(parents[1:], skeleton.PARENTS[1:]):
            raise ConfigError(f"MANO model {path}: kintree_table differs from MANO's 16-joint tree")
        self.use_pca, self.ncomps = use_pca, ncomps
        if use_pca:
            self.register_buffer("components", torch.tensor(_dense(data["hands_components"])[:ncomps], **f64))
            self.register_buffer("hands_mean", torch.tensor(_dense(data.get("hands_mean", np.zeros(45))), **f64))
        self.side = "left" if "left" in path.name.lower() else "right"

    def vertices_and_joints(self, theta, beta, R, t):
        dt = theta.dtype
        B = theta.shape[0]
        if self.use_pca:
            theta = theta.double() @ self.components + self.hands_mean
        v_shaped = self.v_template + torch.einsum("vck,bk->bvc", self.shapedirs[..., :beta.shape[1]], beta.double())
        J = torch.einsum("jv,bvc->bjc", self.J_regressor, v_shaped)
        rots = axis_angle_to_matrix(theta.double().reshape(B, 15, 3))
        eye = torch.eye(3, dtype=torch.float64, device=theta.device)
        pose_feature = (rots - eye).reshape(B, -1)
        v_posed = v_shaped + torch.einsum("vck,bk->bvc", self.posedirs, pose_feature)
        G = _chain(torch.cat([eye.expand(B, 1, 3, 3), rots], 1), J)
        # remove the rest joint locations so G acts on rest-pose vertices
        G_rest = G.clone()
        G_rest[:, :, :3, 3] -= (G[:, :, :3, :3] @ J[..., None])[..., 0]
        T = torch.einsum("vj,bjmn->bvmn", self.weights, G_rest)
        verts = (T[..., :3, :3] @ v_posed[..., None])[..., 0] + T[..., :3, 3]
        joints = G[:, :, :3, 3]
        Rg, tg = R.double(), t.double()
        verts = verts @ Rg.transpose(1, 2) + tg[:, None]
        joints = joints @ Rg.transpose(1, 2) + tg[:, None]
        return verts.to(dt), joints.to(dt)

    def forward(self, theta, beta, R, t):
        verts, joints = self.vertices_and_joints(theta, beta, R, t)
        kp = torch.cat([joints, verts[:, list(TIP_VERTICES)]], 1)
        return kp[:, skeleton.OPENPOSE_FROM_MANO]


def build_mano_layer(side: str, model_dir: str | None = None, use_pca: bool = False, ncomps: int = 45) -> HandLayer:
    """The user's MANO model for ``side`` when ``model_dir`` holds it, else the open skeleton."""
    if model_dir:
        path = Path(model_dir) / f"MANO_{side.upper()}.pkl"
        if not path.is_file():
            raise ConfigError(f"mano.model_dir={model_dir}: {path.name} not found")
        return MANOModel(path, use_pca=use_pca, ncomps=ncomps)
    return OpenSkeleton(side)
