"""Registries ``retargeter`` and ``arm_ik``.

retargeter: ``retarget(joints3d, hand) -> HandMotion``: from MANO joints [T,21,3] (world frame) to robot
hand joint angles [T,nh] and the floating base pose [T,4,4]. Optionally a keyword ``objects`` (name ->
(mesh in the object frame, poses [T,4,4] world)): the objects this hand holds in the demo, which the
pipeline then passes (``fingertip_ik`` keeps the person's fingertip contacts on them).
arm_ik: ``solve(robot, base_poses, q_init) -> ArmMotion``: arm joint angles [T,na] that put the hand
base at the given poses, with per-frame position/orientation residuals and a reachable mask.
Optionally ``solve_scene(scene, robots, base_poses, q, q_init) -> [ArmMotion]``: every robot at once,
given the MuJoCo scene and the full-body trajectory with the hands' joints filled in (so that it can keep
the arms clear of the table and of each other); the pipeline prefers it where a plug-in has it.
"""
from demobot.registry import Registry

RETARGETER = Registry("retargeter", "retarget(joints3d [T,21,3], hand) -> hand joints [T,nh] + base pose [T,4,4]",
                      methods=("retarget",))
ARM_IK = Registry("arm_ik", "solve(robot, base_poses [T,4,4], q_init) -> arm joints [T,na] + residuals",
                  methods=("solve",))
