"""The bundled catalogue of common pipe and collar sizes (``data/catalogue.toml``)."""
from __future__ import annotations

import functools
import tomllib
from importlib import resources

from ..errors import CaseError

__all__ = ["catalogue", "lookup"]


@functools.lru_cache(maxsize=1)
def catalogue() -> dict[str, dict]:
    """All entries, name → raw fields (values as written, with units)."""
    text = resources.files("drillstring").joinpath("data/catalogue.toml").read_text(encoding="utf-8")
    return tomllib.loads(text)


def _key(name: str) -> str:
    return " ".join(name.lower().replace('"', " in").split())


def lookup(name: str, field: str = "catalogue") -> dict:
    """Fields of the catalogue entry ``name`` (case- and space-insensitive)."""
    if not isinstance(name, str):   # a number or a boolean from a case file (found by the fuzzer)
        raise CaseError(field, name, "a catalogue name (text), e.g. '5 in DP 19.5 ppf'")
    entries = {_key(k): v for k, v in catalogue().items()}
    try:
        return dict(entries[_key(name)])
    except KeyError:
        raise CaseError(field, name, "not in the catalogue; known entries: "
                        + ", ".join(sorted(catalogue()))) from None
