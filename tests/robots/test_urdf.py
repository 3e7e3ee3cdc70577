import pytest

from demobot.errors import ConfigError
from demobot.robots import assets
from demobot.robots.urdf import compose_chain


def test_panda_allegro_chain_drops_the_gripper_and_names_parts():
    urdf, names = compose_chain("panda", "allegro_right", prefix="r/")
    assert len(names.arm_joints) == 7 and len(names.hand_joints) == 16
    assert "panda_finger_joint1" not in urdf and "panda_hand" not in urdf
    assert names.flange == "r/panda_link8" and names.palm == "r/palm_link"
    assert names.fingertips[-1] == "r/link_15.0_tip"  # thumb last
    assert names.effort["r/panda_joint1"] == 87.0 and names.velocity["r/panda_joint7"] == 2.61


def test_ur3_chain():
    _, names = compose_chain("ur3", "allegro_right")
    assert len(names.arm_joints) == 6 and names.flange == "tool0" and names.base_link == "base_link"


def test_unknown_robot_and_missing_assets_are_clear(monkeypatch, tmp_path):
    with pytest.raises(ConfigError, match=r"unknown arm 'kuka'"):
        compose_chain("kuka", "allegro_left")
    monkeypatch.setenv("DEMOBOT_ROBOT_ASSETS", str(tmp_path))
    monkeypatch.setattr(assets.sys, "path", [])
    monkeypatch.setattr(assets.site, "getsitepackages", lambda: [])
    monkeypatch.setattr(assets.site, "getusersitepackages", lambda: "")
    assets.robots_dir.cache_clear()
    try:
        with pytest.raises(ConfigError, match="robot assets not found"):
            assets.urdf_path("panda")
    finally:
        assets.robots_dir.cache_clear()
