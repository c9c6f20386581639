"""Lazy package exports (PEP 562): a package names its public API without importing it.

A package ``__init__`` that imported every submodule made ``import drillstring.transient.spec``
(a light pydantic table) pull in numba, xarray and the whole FE model. With :func:`exports`
the names are listed once and each submodule is imported on first access::

    from .._lazy import exports
    __getattr__, __dir__, __all__ = exports(__name__, {"prepare": ".run", "SimulationSpec": ".spec"})

``from pkg import name`` and ``pkg.name`` behave as with an eager import, also for a name that is
a submodule's name too (``torsion.run_case``, ``lumped.derive``): importing a submodule makes
the import system set it as the package attribute, which would hide the function of that name;
the package's module class drops that assignment, so ``pkg.run_case`` is the function, as after
an eager ``from .run_case import run_case`` (the submodule stays in ``sys.modules``).
"""
from __future__ import annotations

import importlib
import sys
import types
from typing import Callable


class _Package(types.ModuleType):
    """A package whose exported names are never shadowed by submodules of the same name."""

    def __setattr__(self, name: str, value) -> None:
        if isinstance(value, types.ModuleType) and name in self.__dict__.get("_lazy_exports", ()):
            return
        super().__setattr__(name, value)


def exports(package: str, names: dict[str, str]) -> tuple[Callable, Callable, list[str]]:
    """``__getattr__``, ``__dir__`` and ``__all__`` for ``package``.

    ``names`` maps each public name to the relative module that defines it (``".run"``).
    """
    def __getattr__(name: str):
        try:
            module = names[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        value = getattr(importlib.import_module(module, package), name)
        setattr(sys.modules[package], name, value)   # later lookups skip this function
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(names))

    module = sys.modules[package]
    module._lazy_exports = frozenset(names)
    module.__class__ = _Package
    return __getattr__, __dir__, list(names)
