"""Does the hole take the peg the same in MuJoCo Warp as in CPU MuJoCo? On the GPU (mujoco_warp) single_one_step's
insert on rigid objects completed 0 of ~600 attempts per iteration for 150 iterations, where a CPU A/B (CPU MuJoCo)
on the same scene completed 158 of 978. The task's scene file (its arm, base and peg), the base rested, the upright
peg released over the hole's mouth at W offsets (0 to 0.8 mm, the 1-mm clearance) and tilts (0 to 3 deg): per
backend, how deep each peg is after 1 s (mm under the mouth; the floor is at the hole's depth), then pressed down with
20 N for 1 s.

    python docs/results/gpu_session41/single_cpu/peg_drop_backends.py .bench/train_single_one_step_rigid_scene.pkl
"""
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[4]))
from demobot.scene.scene import Scene  # noqa: E402
from demobot.sim.mujoco_cpu import MujocoCPUSim  # noqa: E402

W = 8
OFFSETS = np.linspace(0.0, 0.8e-3, W)  # along x (m)
TILTS = np.deg2rad(np.linspace(0.0, 3.0, W))  # about y


def hold_home(info):
    """The arm's PD to its home pose (its actuators are torques), so it stays out of the way."""
    qa, da = torch.as_tensor(info.actuator_qpos_adr), torch.as_tensor(info.actuator_dof_adr)
    kp, kd, eff = (torch.as_tensor(x, dtype=torch.float64) for x in (info.kp, info.kd, info.effort))
    target = torch.as_tensor(info.home_qpos, dtype=torch.float64)[qa]

    def ctrl(sim):
        q, qd = sim.get("qpos")[:, qa].double().cpu(), sim.get("qvel")[:, da].double().cpu()
        return (kp * (target - q) - kd * qd).clamp(-eff, eff)

    return ctrl


def run(sim, scene, label: str) -> None:
    info, m = scene.info, scene.model
    base, peg = info.object("base"), info.object("peg")
    sim.reset(torch.ones(W, dtype=torch.bool))
    hold = hold_home(info)
    for _ in range(50):
        sim.step(1, hold)
    qpos = sim.get("qpos").clone()
    bpos = sim.get("xpos")[:, base.body].double().cpu()  # the base may be fixed (no joint)
    top = [float(m.geom_pos[g][2] + m.geom_size[g][2]) for g in range(m.ngeom) if m.geom_bodyid[g] == base.body]
    mouth = bpos[:, 2] + max(top)
    # the peg's cylinder's bottom in its body's frame (upright): the body's origin need not be its centre
    bottom = min(float(m.geom_pos[g][2] - m.geom_size[g][1]) for g in range(m.ngeom) if m.geom_bodyid[g] == peg.body)
    q = qpos[:, peg.qpos_adr:peg.qpos_adr + 7]
    q[:, 0] = bpos[:, 0].float() + torch.as_tensor(OFFSETS, dtype=q.dtype)
    q[:, 1] = bpos[:, 1].float()
    q[:, 2] = (mouth - bottom + 0.005).float()
    q[:, 3] = torch.as_tensor(np.cos(TILTS / 2), dtype=q.dtype)
    q[:, 4] = 0
    q[:, 5] = torch.as_tensor(np.sin(TILTS / 2), dtype=q.dtype)
    q[:, 6] = 0
    sim.set("qpos", qpos)
    sim.set("qvel", torch.zeros_like(sim.get("qvel")))
    sim.forward()
    n = int(1.0 / m.opt.timestep)
    for _ in range(n):
        sim.step(1, hold)
    depth = (mouth - (sim.get("qpos")[:, peg.qpos_adr + 2].double().cpu() + bottom)) * 1e3
    print(f"{label}: peg's bottom under the mouth after 1 s (mm): " + " ".join(f"{x:.1f}" for x in depth.tolist()))
    print(f"  (offsets mm: {' '.join(f'{o * 1e3:.2f}' for o in OFFSETS)}; tilts deg: "
          f"{' '.join(f'{np.rad2deg(t):.1f}' for t in TILTS)}; contacts now: {sim.contact_count().tolist()})")


def main() -> None:
    scene = Scene.load(sys.argv[1])
    m = scene.model
    print(f"{sys.argv[1]}: timestep {m.opt.timestep}, peg and base geoms: " + ", ".join(
        f"{m.geom(g).name or g}:{int(m.geom_type[g])} solref {m.geom_solref[g].round(4).tolist()}"
        for g in range(m.ngeom) if m.geom_bodyid[g] in (scene.info.object('peg').body,)))
    run(MujocoCPUSim(scene, num_worlds=W, nthread=1), scene, "CPU MuJoCo")
    from demobot.sim.mujoco_warp import MujocoWarpSim
    run(MujocoWarpSim(scene, num_worlds=W, device="cpu", nconmax=64, njmax=256), scene, "MuJoCo Warp (CPU kernels)")


if __name__ == "__main__":
    main()
