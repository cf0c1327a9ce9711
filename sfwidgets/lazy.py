"""Package names that load on first use (PEP 562): one rule for every package facade.

A package lists ``name -> (module, attribute)`` (attribute None: the module itself) and gets a
module ``__getattr__`` that imports the module when the name is first asked for and keeps the
value in the package's namespace, so the next lookup costs nothing. ``import sfwidgets`` and
``import sfwidgets.widgets`` stay cheap: a kernel that only tugs never loads plotly.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from importlib import import_module

__all__ = ["lazy_names"]


def lazy_names(
    package: str, names: Mapping[str, tuple[str, str | None]], namespace: dict, rehome: frozenset = frozenset()
) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for ``package`` whose ``names`` load on first use into
    ``namespace`` (its ``globals()``). Callables named in ``rehome`` take the package as their
    ``__module__``, so reprs, docs and saved references show the path users import them from."""

    def __getattr__(name: str):
        try:
            module_name, attr = names[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        module = import_module(module_name)
        value = module if attr is None else getattr(module, attr)
        if name in rehome and callable(value):
            value.__module__ = package
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(names))

    return __getattr__, __dir__
