"""How far the insert's goal is from the simulated hole: single_one_step's scene (its base fixed at the task's
pose) and processed demo, one world at reset; the peg's insert goal keypoints under env.assembly_goal=world (the
demo's) and =hole (carried with the base) against the hole's axis (the base's frame origin, its z axis):
each keypoint's distance across the axis (mm) and the lowest one's height above the hole's floor (mm).

    python docs/results/gpu_session40/single_cpu/goal_offset.py [TASK] [PROCESSED]
"""
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "sync_lift_session15"))
from policy_io import sync_env  # noqa: E402


def main() -> None:
    task = sys.argv[1] if len(sys.argv) > 1 else "single_one_step"
    processed = sys.argv[2] if len(sys.argv) > 2 else f".bench/processed_{task}_smooth"
    labels = None
    for mode in ("world", "hole"):
        env = sync_env(1, [f"env.assembly_goal={mode}"], processed, task=task)
        env.reset()
        labels = [s.label for s in env.task.segments]
        seg = torch.tensor([labels.index("insert")])
        rd = env.reader.read()
        goal = env.subgoals.goal_keypoints(rd, seg, env.task.assembly["peg"])[0]
        hole = env.task.assembly["hole"]
        o, q = rd.pos[hole][0], rd.quat[hole][0]
        from demobot.utils.rotations import quat_apply
        z = quat_apply(q.unsqueeze(0), torch.tensor([[0.0, 0.0, 1.0]]))[0]
        rel = goal - o
        along = rel @ z
        across = torch.linalg.norm(rel - along.unsqueeze(1) * z, dim=1)
        params = next(o.params for o in env.task.objects if o.name == hole)
        floor = float(params["size"][2]) - float(params["hole_depth"])  # the frame's origin: the block's bottom
        print(f"env.assembly_goal={mode}: the insert goal's keypoints {' '.join(f'{1e3 * a:.2f}' for a in across)} "
              f"mm across the hole's axis; the lowest {1e3 * (float(along.min()) - floor):.2f} mm above its floor")


if __name__ == "__main__":
    main()
