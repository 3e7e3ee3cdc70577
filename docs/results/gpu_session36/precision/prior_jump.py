"""How far sync's prior jumps at the pre-insert -> insert switch, by when the pre-insert is met: a_demo at the
insert's first frame less a_demo t s into the pre-insert, for the right arm and hand (norm over joints, rad, and
the largest joint). A sub-goal met early restarts the prior at the next segment's first frame, so the jump is the
demo motion skipped (the report's temporal segments; env.switch_blend_s and env.goal_min_phase act on it).

    [PROCESSED=.bench/processed_sync_smooth] python docs/results/gpu_session36/precision/prior_jump.py
"""
import os
import sys
from pathlib import Path

import torch

R = Path(__file__).resolve().parents[2]
for sub in ("sync_lift_session15", "sync_grasp_session11"):
    sys.path.insert(0, str(R / sub))
from lift_trace import make  # noqa: E402

PRE_INSERT, INSERT = 3, 4


def main() -> None:
    env, _ = make(os.environ.get("PROCESSED", ".bench/processed_sync_smooth"), ["scene_file=.bench/train_sync_scene.pkl"])
    prior, right = env.prior, env.sim.info.robots[1]
    names, ids = env.sim.info.actuator_joint_names(), list(right.actuator_ids)
    dur = prior.seg_duration
    print("segment durations (s):", [round(float(x), 2) for x in dur])
    start = prior.action(torch.tensor([INSERT]), torch.tensor([0.0]))[0]
    for t in (0.1, 0.2, 0.5, 1.0, 1.5, float(dur[PRE_INSERT]) - 0.02):
        jump = (start - prior.action(torch.tensor([PRE_INSERT]), torch.tensor([t]))[0])[ids]
        arm, hand = jump[:right.n_arm], jump[right.n_arm:]
        ka, kh = int(arm.abs().argmax()), int(hand.abs().argmax())
        print(f"pre-insert met at {t:.2f} s: right arm {float(arm.norm()):.3f} rad (largest {float(arm[ka]):+.3f} "
              f"{names[ids[ka]]}), hand {float(hand.norm()):.3f} (largest {float(hand[kh]):+.3f} "
              f"{names[ids[right.n_arm + kh]]})")


if __name__ == "__main__":
    main()
