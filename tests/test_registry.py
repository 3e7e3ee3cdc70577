import sys
import textwrap
import warnings

import pytest

from demobot.errors import ConfigError, ContractError
from demobot.registry import Registry


class Base:
    pass


def make():
    reg = Registry("widget", "a test kind", base=Base)

    @reg.register("good")
    class Good(Base):
        def __init__(self, size: int = 1):
            self.size = size

    return reg, Good


def test_register_get_build():
    reg, Good = make()
    assert reg.get("good") is Good
    assert reg.build({"name": "good", "size": 3}).size == 3
    assert "good" in reg and reg.names() == ["good"]


def test_unknown_name_lists_available():
    reg, _ = make()
    with pytest.raises(ConfigError, match=r"unknown widget plug-in 'bad': available \['good'\]"):
        reg.get("bad")


def test_duplicate_name_is_an_error():
    reg, _ = make()
    with pytest.raises(ContractError, match="registered twice"):
        reg.register("good", type("Other", (Base,), {}))


def test_contract_checked_at_build():
    reg, _ = make()
    reg.register("not_a_base", lambda: object())
    with pytest.raises(ContractError, match="not a"):
        reg.build({"name": "not_a_base"})
    r2 = Registry("thing", "needs run()", methods=("run",))
    r2.register("norun", lambda: object())
    with pytest.raises(ContractError, match=r"lacks \['run'\]"):
        r2.build({"name": "norun"})


def test_unknown_and_missing_parameters_name_the_field():
    reg, _ = make()
    with pytest.raises(ConfigError, match=r"unknown parameter\(s\) \['colour'\]"):
        reg.build({"name": "good", "colour": "red"})
    with pytest.raises(ConfigError, match="no 'name' field"):
        reg.build({"size": 2})


def test_dotted_path(tmp_path, monkeypatch):
    (tmp_path / "mywidgets.py").write_text(textwrap.dedent("""
        from tests.test_registry import Base
        class Big(Base):
            def __init__(self, size=10):
                self.size = size
    """))
    monkeypatch.syspath_prepend(str(tmp_path))
    reg, _ = make()
    assert reg.build({"name": "mywidgets:Big"}).size == 10
    with pytest.raises(ConfigError, match="cannot be imported"):
        reg.get("nosuchmodule_xyz:Big")


def test_entry_point_plugins_load_and_broken_ones_warn(tmp_path, monkeypatch, builtin):
    """A fake installed distribution declares two plug-ins in the demobot.plugins entry-point group."""
    dist = tmp_path / "fakeplug-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: fakeplug\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text("[demobot.plugins]\ngood = fakeplug_terms\nbroken = fakeplug_broken\n")
    (tmp_path / "fakeplug_terms.py").write_text(textwrap.dedent("""
        from demobot.rewards.base import RewardTerm
        from demobot.rewards.registry import REWARD_TERM
        @REWARD_TERM.register("fake_ep_term")
        class FakeTerm(RewardTerm):
            def value(self, ctx):
                return ctx.object_height
    """))
    (tmp_path / "fakeplug_broken.py").write_text("raise RuntimeError('this plug-in is broken')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    from demobot.rewards.registry import REWARD_TERM

    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        builtin.load_entry_points()
    assert "fake_ep_term" in REWARD_TERM
    assert any("fakeplug_broken" in str(x.message) and "broken" in str(x.message) for x in w)
    sys.modules.pop("fakeplug_terms", None)
