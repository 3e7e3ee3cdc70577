"""Registries ``object_estimator`` and ``pose_refiner``.

object_estimator: ``estimate(demo, context) -> dict[str, ObjectTrack]``: per object, T_cam_obj [T,4,4]
in the camera frame and a valid mask [T]. ``context`` offers what earlier stages know: the task's
initial layout (``init_poses``), ``table_top`` and the aligned ``hand_joints`` [T,H,21,3].
pose_refiner: ``refine(tracks, task, keyframes) -> dict[str, ObjectTrack]``: world-frame object poses
after the task-aware objective f_task (report sec. 3.1); the input tracks are left unchanged.
"""
from demobot.registry import Registry

OBJECT_ESTIMATOR = Registry("object_estimator", "estimate(demo, context) -> {object: ObjectTrack of 4x4 poses in the camera}",
                            methods=("estimate",))
POSE_REFINER = Registry("pose_refiner", "refine(tracks, task, keyframes) -> {object: ObjectTrack} minimising f_task",
                        methods=("refine",))
