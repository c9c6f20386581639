"""Lazy package exports (PEP 562): a package names its public API without importing it.

A package ``__init__`` that imported every submodule made ``import drillstring.transient.spec``
(a light pydantic table) pull in numba, xarray and the whole FE model. With :func:`exports`
the names are listed once and each submodule is imported on first access::

    from .._lazy import exports
    __getattr__, __dir__, __all__ = exports(__name__, {"prepare": ".run", "SimulationSpec": ".spec"})

``from pkg import name`` and ``pkg.name`` behave as with an eager import. A name that is also a
submodule's name (``torsion.run_case``) must stay an eager import: the import system sets the
submodule as the package attribute, which a module ``__getattr__`` cannot override.
"""
from __future__ import annotations

import importlib
import sys
from typing import Callable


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

    return __getattr__, __dir__, list(names)
