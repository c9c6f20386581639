"""Hole sections along MD: riser above the mudline, casing, open hole.

Each section has an inner diameter (the diameter the string can touch) and its own wall
parameters: friction coefficient, contact stiffness (N/m per contact), coefficient of
restitution (for contact damping, seed 002 eqs. 2–3). One source of truth: every model asks
:meth:`Hole.at` for the values at the MDs it needs.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..errors import CaseError

__all__ = ["HoleSection", "Hole", "HoleProps", "HOLE_KINDS"]

HOLE_KINDS = ("riser", "casing", "liner", "open_hole")


@dataclass(frozen=True)
class HoleSection:
    """One section from ``md_top`` to ``md_bottom`` (m) with inner diameter ``diameter`` (m)."""

    kind: str
    md_top: float
    md_bottom: float
    diameter: float
    friction: float
    contact_stiffness: float
    restitution: float
    name: str = ""


@dataclass(frozen=True)
class HoleProps:
    """Hole properties at a set of MDs (arrays of the same length)."""

    diameter: np.ndarray
    friction: np.ndarray
    contact_stiffness: np.ndarray
    restitution: np.ndarray
    kind: list
    section: np.ndarray  # index into Hole.sections


class Hole:
    """The hole from surface to TD as contiguous sections.

    Where sections overlap (a casing string set inside open hole drilled earlier), the
    section listed later in the case wins only where the earlier does not reach; the caller
    gives them top to bottom. Gaps between sections are an error.
    """

    def __init__(self, sections: Sequence[HoleSection]):
        secs = sorted(sections, key=lambda s: s.md_top)
        if not secs:
            raise CaseError("hole", [], "at least one hole section is needed")
        for k, s in enumerate(secs):
            if s.md_bottom <= s.md_top:
                raise CaseError(f"hole[{k}].md_bottom", s.md_bottom, f"must be greater than md_top {s.md_top:g} m")
            if s.diameter <= 0:
                raise CaseError(f"hole[{k}].diameter", s.diameter, "must be > 0")
            if s.friction < 0:
                raise CaseError(f"hole[{k}].friction", s.friction, "friction coefficient must be ≥ 0")
            if s.contact_stiffness <= 0:
                raise CaseError(f"hole[{k}].contact_stiffness", s.contact_stiffness, "must be > 0 N/m")
            if not 0 < s.restitution <= 1:
                raise CaseError(f"hole[{k}].restitution", s.restitution, "coefficient of restitution must be in (0, 1]")
        for k in range(1, len(secs)):
            if secs[k].md_top > secs[k - 1].md_bottom + 1e-6:
                raise CaseError(f"hole[{k}].md_top", secs[k].md_top,
                                f"gap in the hole: the previous section ends at {secs[k - 1].md_bottom:g} m")
        self.sections = tuple(secs)
        # boundaries: a point belongs to the deepest section whose top is above it
        self._tops = np.array([s.md_top for s in secs])
        self._bottom = max(s.md_bottom for s in secs)
        self._arrays = {
            name: np.array([getattr(s, name) for s in secs])
            for name in ("diameter", "friction", "contact_stiffness", "restitution")
        }

    @property
    def td(self) -> float:
        return float(self._bottom)

    def index_at(self, md) -> np.ndarray:
        md = np.atleast_1d(np.asarray(md, dtype=float))
        bad = (md < self._tops[0] - 1e-9) | (md > self._bottom + 1e-9)
        if np.any(bad):
            raise CaseError("md", float(md[bad][0]), f"outside the hole {self._tops[0]:g}–{self._bottom:g} m")
        # a point at a boundary belongs to the section below it, except at TD
        return np.clip(np.searchsorted(self._tops, md, side="right") - 1, 0, len(self.sections) - 1)

    def at(self, md) -> HoleProps:
        """Hole properties at measured depths ``md`` (m)."""
        i = self.index_at(md)
        a = self._arrays
        return HoleProps(a["diameter"][i], a["friction"][i], a["contact_stiffness"][i],
                         a["restitution"][i], [self.sections[j].kind for j in i], i)

    def diameter_at(self, md) -> np.ndarray:
        return self._arrays["diameter"][self.index_at(md)]

    def friction_at(self, md) -> np.ndarray:
        return self._arrays["friction"][self.index_at(md)]

    def boundaries(self) -> np.ndarray:
        """MDs where the hole changes (section tops, and TD)."""
        return np.unique(np.concatenate([self._tops, [self._bottom]]))
