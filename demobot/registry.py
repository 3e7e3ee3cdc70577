"""The plug-in registry (modelled on fvcore's ``Registry``), one instance per plug-in kind.

A plug-in is a class or factory registered under a name. A config group file selects it by that name
(``name: reach``) or by a dotted path (``name: my_pkg.terms:Tilt``) and holds its parameters;
:meth:`Registry.build` instantiates it and checks the registry's contract on the result.

``python -m demobot.registry`` prints every registered plug-in by kind, third-party ones included.
"""
from __future__ import annotations

import importlib
import inspect
from typing import Any, Callable, Iterator, Mapping

from demobot.errors import ConfigError, ContractError


class Registry:
    """Name -> plug-in for one kind. ``contract`` is checked on every object :meth:`build` returns."""

    def __init__(self, kind: str, doc: str, base: type | None = None, methods: tuple[str, ...] = ()):
        self.kind, self.doc, self.base, self.methods = kind, doc, base, methods
        self._obj: dict[str, Any] = {}
        self._origin: dict[str, str] = {}

    def register(self, name: str | None = None, obj: Any = None) -> Any:
        """``@REG.register()`` / ``@REG.register("name")`` as a decorator, or ``REG.register("n", obj)``."""
        if obj is not None:
            self._add(name or obj.__name__, obj)
            return obj

        def deco(o):
            self._add(name or o.__name__, o)
            return o

        return deco

    def _add(self, name: str, obj: Any) -> None:
        if name in self._obj and self._obj[name] is not obj:
            raise ContractError(
                f"{self.kind} plug-in '{name}' is registered twice: {self._origin[name]} and {_where(obj)}")
        self._obj[name], self._origin[name] = obj, _where(obj)

    def get(self, name: str) -> Any:
        if ":" in name:  # a dotted path lets a user try a plug-in before registering it
            module, _, attr = name.partition(":")
            try:
                return getattr(importlib.import_module(module), attr)
            except (ImportError, AttributeError) as e:
                raise ConfigError(f"{self.kind} plug-in '{name}' cannot be imported: {e}") from None
        if name not in self._obj:
            raise ConfigError(f"unknown {self.kind} plug-in '{name}': available {sorted(self._obj)}")
        return self._obj[name]

    def build(self, cfg: Mapping[str, Any] | None = None, /, **extra: Any) -> Any:
        """Instantiate from a config mapping ``{name: ..., <params>}`` plus keyword arguments."""
        cfg = dict(cfg or {})
        if "name" not in cfg:
            raise ConfigError(f"{self.kind} config has no 'name' field: {sorted(cfg)}")
        name = cfg.pop("name")
        factory = self.get(name)
        params = {**cfg, **extra}
        _check_params(self.kind, name, factory, params)
        obj = factory(**params)
        self.check(name, obj)
        return obj

    def check(self, name: str, obj: Any) -> None:
        if self.base is not None and not isinstance(obj, self.base):
            raise ContractError(f"{self.kind} plug-in '{name}' built a {type(obj).__name__}, "
                                f"not a {self.base.__module__}.{self.base.__name__}")
        missing = [m for m in self.methods if not callable(getattr(obj, m, None))]
        if missing:
            raise ContractError(f"{self.kind} plug-in '{name}' lacks {missing} (contract: {self.doc})")

    def names(self) -> list[str]:
        return sorted(self._obj)

    def origin(self, name: str) -> str:
        return self._origin[name]

    def __contains__(self, name: str) -> bool:
        return name in self._obj

    def __iter__(self) -> Iterator[tuple[str, Any]]:
        return iter(sorted(self._obj.items()))

    def __len__(self) -> int:
        return len(self._obj)

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}, {self.names()})"


def _where(obj: Any) -> str:
    return f"{getattr(obj, '__module__', '?')}.{getattr(obj, '__qualname__', repr(obj))}"


def _check_params(kind: str, name: str, factory: Callable, params: dict) -> None:
    """Unknown parameters are a config error naming the field, not a TypeError from deep inside."""
    try:
        sig = inspect.signature(factory)
    except (TypeError, ValueError):
        return
    ps = sig.parameters.values()
    if any(p.kind is p.VAR_KEYWORD for p in ps):
        return
    allowed = {p.name for p in ps if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)}
    unknown = sorted(set(params) - allowed)
    if unknown:
        raise ConfigError(f"{kind} plug-in '{name}': unknown parameter(s) {unknown}; it takes {sorted(allowed)}")
    required = [p.name for p in ps if p.default is p.empty and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
    missing = [r for r in required if r not in params]
    if missing:
        raise ConfigError(f"{kind} plug-in '{name}': missing parameter(s) {missing}")


def main() -> None:
    import argparse

    from demobot import plugin_loader as plugins

    ap = argparse.ArgumentParser(prog="python -m demobot.registry", description=__doc__.splitlines()[0])
    ap.add_argument("--module", "-m", action="append", default=[], help="also import this plug-in module")
    args = ap.parse_args()
    plugins.load_all(args.module)
    for kind, reg in plugins.REGISTRIES.items():
        print(f"{kind}  ({len(reg)})  {reg.doc}")
        for name, _ in reg:
            print(f"    {name:<24} {reg.origin(name)}")


if __name__ == "__main__":
    main()
