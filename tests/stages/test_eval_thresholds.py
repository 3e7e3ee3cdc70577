"""stage=eval's thresholds: the curricula's ends (final), or where the checkpoint's curricula had got to (trained)."""
from types import SimpleNamespace

import pytest
from omegaconf import OmegaConf

from demobot.curricula.pre_grasp import PreGrasp
from demobot.curricula.threshold_anneal import GoalThreshold, ReachThreshold
from demobot.errors import ConfigError
from demobot.stages.eval import _set_thresholds


def _env():
    return SimpleNamespace(c=SimpleNamespace(curricula={"goal_threshold": GoalThreshold(),
                                                        "reach_threshold": ReachThreshold(), "pre_grasp": PreGrasp()}))


def _th(env):
    return {k: v for c in env.c.curricula.values() for k, v in c.thresholds().items()}


def test_final_sets_every_threshold_curriculum_to_its_end():
    env = _env()
    _set_thresholds(OmegaConf.create({"eval": {"thresholds": "final"}}), env, None)
    assert _th(env) == {"delta_goal": pytest.approx(0.002), "delta_reach": pytest.approx(0.01)}


def test_trained_takes_the_checkpoints_curricula_and_the_start_for_the_prior():
    env = _env()
    state = {"env": {"curricula": {"goal_threshold": {"delta": 0.03}, "reach_threshold": {"delta": 0.02}}}}
    _set_thresholds(OmegaConf.create({"eval": {"thresholds": "trained"}}), env, state)
    assert _th(env) == {"delta_goal": pytest.approx(0.03), "delta_reach": pytest.approx(0.02)}
    prior = _env()
    _set_thresholds(OmegaConf.create({"eval": {"thresholds": "trained"}}), prior, None)
    assert _th(prior) == {"delta_goal": pytest.approx(0.15), "delta_reach": pytest.approx(0.05)}


def test_an_unknown_mode_is_a_config_error_naming_the_field():
    with pytest.raises(ConfigError, match="eval.thresholds='best'"):
        _set_thresholds(OmegaConf.create({"eval": {"thresholds": "best"}}), _env(), None)
