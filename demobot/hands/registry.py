"""Registry ``hand_estimator``.

Contract: a plug-in is built from its config and has ``estimate(demo) -> dict[str, HandTrack]``
(one track per hand, "left"/"right"), where a track holds per frame the MANO parameters
theta [T,45], beta [T,10], R [T,3,3], t [T,3], the estimator's own intrinsics K_hat [T,3,3],
the 2D joints [T,21,2] in OpenPose order and a valid mask [T].
"""
from demobot.registry import Registry

HAND_ESTIMATOR = Registry("hand_estimator", "estimate(demo) -> {hand: HandTrack of MANO params, K_hat, 2D joints}",
                          methods=("estimate",))
