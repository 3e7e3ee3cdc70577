"""``curriculum=pre_grasp``: hold the hand open during reach segments, so reaching is arm control only.

``ablation=no_pregrasp`` drops it from the curriculum list.
"""
import torch

from demobot.curricula.base import Curriculum
from demobot.curricula.registry import CURRICULUM
from demobot.tasks.spec import STAGE_TYPES

_REACH = STAGE_TYPES.index("reach")


@CURRICULUM.register("pre_grasp")
class PreGrasp(Curriculum):
    def modify_targets(self, q_des, stage, hand_dims, open_pose):
        """q_des [N,nu]; stage [N]; hand_dims [nh] actuator indices of the acting hand; open_pose [nh]."""
        reach = (stage == _REACH).unsqueeze(1)
        held = q_des.clone()
        held[:, hand_dims] = torch.where(reach, open_pose.expand(q_des.shape[0], -1), q_des[:, hand_dims])
        return held
