"""Where sync's peg lean at the pre-insert -> insert switch comes from: the hand turning with the arm, or the peg
turning in the hand. A checkpoint's mean policy, world 0 without reset noise (switch_trace.py's env). Per control
step from 0.1 s before the insert's switch to AFTER steps after it: the peg's axis from the vertical (deg), the right
palm's turn since the switch (deg, its rotation angle), the peg's turn in the palm's frame since the switch (deg) and
the largest change of the right hand's and arm's executed targets per joint (rad) with the joint's name. A peg that
leans while the palm does not turn is pivoting in the grasp; one that leans with the palm is the arm. DELTA_GOAL: the
goal threshold (m; the curriculum's, as insert.py sets it).

    [AFTER=12] [DELTA_GOAL=0.01] [PROCESSED=.bench/processed_sync_smooth] python docs/results/gpu_session36/precision/lean_source.py \
        <checkpoint.pt> [overrides]
"""
import math
import os
import sys
from pathlib import Path

import torch

R = Path(__file__).resolve().parents[2]
for sub in ("sync_lift_session15", "sync_grasp_session11", "sync_switch_session24"):
    sys.path.insert(0, str(R / sub))
from lift_trace import make  # noqa: E402
from policy_io import load_policy, set_delta_goal  # noqa: E402
from switch_trace import _tilt_deg  # noqa: E402

INSERT, BEFORE = 4, 5


def _quat_mat(q: torch.Tensor) -> torch.Tensor:
    """wxyz -> 3x3 rotation (float64)."""
    w, x, y, z = (float(v) for v in q)
    return torch.tensor([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]], dtype=torch.float64)


def _angle_deg(a: torch.Tensor, b: torch.Tensor) -> float:
    """Angle between two unit vectors, deg."""
    return math.degrees(math.acos(max(-1.0, min(1.0, float(a @ b)))))


def _rot_angle_deg(rel: torch.Tensor) -> float:
    """Rotation angle of a 3x3 rotation, deg."""
    return math.degrees(math.acos(max(-1.0, min(1.0, (float(rel.trace()) - 1) / 2))))


def main() -> None:
    after = int(os.environ.get("AFTER", "12"))
    env, _ = make(os.environ.get("PROCESSED", ".bench/processed_sync_smooth"),
                  ["scene_file=.bench/train_sync_scene.pkl", *sys.argv[2:]])
    act = load_policy(env, sys.argv[1], sample=False)
    set_delta_goal(env, float(os.environ.get("DELTA_GOAL", "0.01")))
    right = env.sim.info.robots[1]
    ids = torch.as_tensor(right.actuator_ids)
    names = [env.sim.info.actuator_joint_names()[int(i)] for i in ids]
    td, rows, prev_target, ref = env.reset(), [], None, None
    for step in range(1, 500):
        td["action"] = act(td)
        target = env.targets(td["action"])[0, ids]
        nxt = env.step(td)["next"]
        r = env.reader.read()
        kp = r.kp["peg"][0].double()
        axis = (kp[-1] - kp[0]) / (kp[-1] - kp[0]).norm()
        palm = _quat_mat(r.palm_quat[0, 1])
        seg = int(env.seg[0])
        if ref is None and seg == INSERT:
            ref = (palm, palm.T @ axis, step)
        change = (target - prev_target).abs() if prev_target is not None else torch.zeros_like(target)
        arm, hand = change[:right.n_arm], change[right.n_arm:]
        line = (f"segment {seg}: peg axis {_tilt_deg(r.kp['peg'][0]):5.1f} deg; largest target change: arm "
                f"{float(arm.max()):.2f} ({names[int(arm.argmax())]}), hand {float(hand.max()):.2f} "
                f"({names[right.n_arm + int(hand.argmax())]})")
        if ref is not None:
            line += (f"; palm turned {_rot_angle_deg(ref[0].T @ palm):5.1f} deg, peg in the palm "
                     f"{_angle_deg(ref[1], palm.T @ axis):5.1f} deg")
        rows.append((step, line))
        prev_target = target
        if (ref is not None and step - ref[2] >= after) or bool(nxt["done"][0]):
            break
        td = nxt.clone()
    if ref is None:
        print("the insert was not reached")
        return
    for step, line in rows[max(0, ref[2] - 1 - BEFORE):]:
        print(f"{(step - ref[2]) * env.dt:+.2f} s {line}")


if __name__ == "__main__":
    main()
