"""The motion prior is trackable: replayed open loop (zero residual) through the actuator, the arms follow it.

Before ``arm_ik=dls_collision`` the prior flipped IK branches (4-5 rad joint steps) and drove the arms
through each other, so no residual within +-0.25 rad could have followed it (replay errors of 2-5 rad).
Without the demo's velocity as the actuator's q_dot_des, the PD damping brakes every demo motion.
"""
from demobot.diagnostics.prior_replay import replay
from demobot.envs.build import make_env
from tests.conftest import compose_config


def replay_arm_errors(art, *overrides) -> dict:
    """Max |q - a| over the arm joints after each control step (mean, p95), demo indexed by global time."""
    cfg = compose_config("+task=sync", "sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0", "curriculum=[]",
                         "ablation=no_segment", *overrides)
    return replay(make_env(cfg, 1, art))["arm_tracking_err_rad"]


def test_the_arms_track_the_replayed_prior_with_the_demo_velocity(sync_processed):
    ff = replay_arm_errors(sync_processed)
    brake = replay_arm_errors(sync_processed, "env.velocity_feedforward=false")
    # measured on the short demo (motions 5x faster than the default demo's): mean 0.061 rad, p95 0.151 with
    # the demo velocity; mean 0.217, p95 0.510 without. The 15-s default demo: mean 0.045 / 0.101 rad.
    assert ff["mean"] < 0.5 * brake["mean"], (ff, brake)
    assert ff["p95"] < 0.25 and ff["mean"] < 0.08, ff
