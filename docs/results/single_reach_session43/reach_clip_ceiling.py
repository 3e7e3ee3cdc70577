"""The reach ceiling of the residual clip, with no policy: for each task and each reach segment, W start offsets drawn
as eval's reset draws them (x, y uniform in +-reset.pos_noise, yaw in +-reset.rot_noise about z; the object's
offset of the segment, untouched until then), the keyframe's palm pose moved with the object (`ReachArm` of
reach_joint_delta.py) and the closest posture within the prior +- 0.25 rad on every arm joint: the share of draws
whose reach (1 cm and 15 deg) some clipped residual can make, with the full rotation and, for an axis-symmetric
object, without the twist about its (upright) axis. A reach that is out of the clip's reach fails whatever the policy.

    [W=256] python docs/results/single_reach_session43/reach_clip_ceiling.py
"""
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from reach_joint_delta import ReachArm, load_task  # noqa: E402

TASKS = [("single_one_step", ".bench/train_single_one_step_rigid_scene.pkl", ".bench/processed_single_one_step_smooth"),
         ("single_multi_step", ".bench/train_single_multi_step_rigid_scene.pkl",
          ".bench/processed_single_multi_step_smooth"),
         ("sync", ".bench/train_sync_scene.pkl", ".bench/processed_sync_smooth"),
         ("async", ".bench/train_async_scene.pkl", ".bench/processed_async")]
POS_NOISE, ROT_NOISE = 0.10, 0.10  # conf/reset: +-10 cm, +-0.1 rad (the report's, sec. 4)


def main() -> None:
    n = int(os.environ.get("W", "256"))
    rng = np.random.default_rng(0)
    print(f"{n} draws of eval's reset noise (+-{POS_NOISE * 100:.0f} cm, +-{ROT_NOISE} rad) per reach; the share a "
          f"residual clipped to 0.25 rad can reach (1 cm, 15 deg): task | segment | robot | object | full rotation | "
          f"twist about the axis free (axis-symmetric objects) | median |offset| of the unreachable (mm)")
    for name, scene_file, processed in TASKS:
        if not Path(processed).exists():
            print(f"  {name}: no {processed} (scripts/stage_gpu.sh TASKS={name} builds it)")
            continue
        scene, task, prior = load_task(name, scene_file, processed)
        robots = [r.name for r in scene.info.robots]
        for i, seg in enumerate(task.segments):
            if seg.stage != "reach":
                continue
            for obj in seg.objects:
                hand = task.hands[obj]
                arm = ReachArm(scene, prior, robots.index(hand), i)
                o = scene.info.object(obj)
                centre = np.asarray(o.init_pos, float)
                xy = rng.uniform(-POS_NOISE, POS_NOISE, (n, 2)) * 1e3
                yaw = np.degrees(rng.uniform(-ROT_NOISE, ROT_NOISE, n))
                full, free = np.zeros(n, bool), np.zeros(n, bool)
                for k in range(n):
                    T = arm.moved_target(centre, xy[k, 0], xy[k, 1], yaw[k])
                    p, rot = arm.closest_within_clip(T, enough=True)
                    full[k] = p < 0.01 and rot < 0.26
                    if o.axis_symmetric and not full[k]:  # what the full rotation reaches, the twist-free does
                        p, rot = arm.closest_within_clip(T, swing=True, enough=True)
                        free[k] = p < 0.01 and rot < 0.26
                    free[k] |= full[k]
                out = np.linalg.norm(xy[~full], axis=1)
                twist = f"{free.mean():.2f}" if o.axis_symmetric else "-"
                far = f"{np.median(out):.0f}" if len(out) else "-"
                print(f"  {name} | {seg.label} | {hand} | {obj} | {full.mean():.2f} | {twist} | {far}", flush=True)


if __name__ == "__main__":
    main()
