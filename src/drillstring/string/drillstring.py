"""The drill string placed in the well: components with MDs, and properties along MD.

Components are listed bit first. The bit sits at ``bit_md``; each component above occupies
``[md_top, md_bottom]``. A component of length ``"fill"`` (normally the drill pipe) takes
whatever length makes the string reach surface. A string that does not reach surface is a
BHA-only model cut at, e.g., the neutral point (seed 004) and must say so
(``reaches_surface = false``).

Properties along MD (:meth:`DrillString.at`) are the one source of truth for every model:
outer/inner diameter, contact diameter (stabilizer blade or tool joint where there is one),
area, second and polar moments of area, moduli, density, mass per length (tool joints
included) and mass eccentricity.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..errors import CaseError
from .components import ComponentSpec

__all__ = ["DrillString", "PlacedComponent", "StringProps"]


@dataclass(frozen=True)
class PlacedComponent:
    """A component with its position in the well (SI)."""

    index: int
    spec: ComponentSpec
    length: float
    md_top: float
    md_bottom: float

    # The spec's fields and derived values (od, id, kind, ...) are delegated explicitly, one
    # property each (added below the class), not through ``__getattr__``: pickle looks up
    # ``__setstate__`` etc. on an instance whose ``spec`` is not set yet, and a ``__getattr__``
    # that reads ``self.spec`` then recursed forever, so a case could not reach another process.

    @property
    def E(self) -> float:
        return self.spec.material[0]

    @property
    def G(self) -> float:
        return self.spec.material[1]

    @property
    def rho(self) -> float:
        return self.spec.material[2]

    @property
    def linear_mass(self) -> float:
        return self.spec.computed_linear_mass

    def label(self) -> str:
        return self.spec.label()


#: What a PlacedComponent reads from its spec: every field and derived property of
#: ComponentSpec (taken from the class, so a field added there is delegated too), except its own
#: ``length`` (the placed length) and E/G/rho/linear_mass (resolved material values, above).
_OWN = ("length", "E", "G", "rho", "linear_mass")
DELEGATED = tuple(name for name in list(ComponentSpec.model_fields)
                  + [k for k, v in vars(ComponentSpec).items() if isinstance(v, property)]
                  if name not in _OWN)


def _delegate(name: str) -> property:
    return property(lambda self: getattr(self.spec, name), doc=f"The spec's ``{name}``.")


for _name in DELEGATED:
    setattr(PlacedComponent, _name, _delegate(_name))
del _name


@dataclass(frozen=True)
class StringProps:
    """String properties at a set of MDs (arrays, SI)."""

    od: np.ndarray
    id: np.ndarray
    contact_od: np.ndarray
    tool_joint_od: np.ndarray  # 0 where the component has no tool joints
    area: np.ndarray
    inertia: np.ndarray
    polar: np.ndarray
    E: np.ndarray
    G: np.ndarray
    rho: np.ndarray
    linear_mass: np.ndarray
    eccentricity: np.ndarray
    component: np.ndarray

    def take(self, index) -> "StringProps":
        return StringProps(**{k: getattr(self, k)[index] for k in self.__dataclass_fields__})


class DrillString:
    """Components placed from the bit (at ``bit_md``) upward.

    Parameters
    ----------
    components:
        Specs, bit first.
    bit_md:
        Measured depth of the bit, m.
    reaches_surface:
        True when the string runs to surface (MD 0); one component may then have
        ``length = "fill"``. False for a BHA-only model.
    top_md:
        MD of the string's top when it reaches surface (0 at the rotary table).
    """

    def __init__(self, components: Sequence[ComponentSpec], bit_md: float, *,
                 reaches_surface: bool = True, top_md: float = 0.0):
        comps = list(components)
        if not comps:
            raise CaseError("string.component", [], "the string needs at least one component")
        if bit_md <= top_md:
            raise CaseError("operation.bit_depth", bit_md, f"must be deeper than the string top {top_md:g} m")
        fills = [k for k, c in enumerate(comps) if c.length == "fill"]
        if len(fills) > 1:
            raise CaseError(f"string.component[{fills[1]}].length", "fill", "only one component may fill")
        fixed = sum(c.length for c in comps if c.length != "fill")
        available = bit_md - top_md
        if fills and not reaches_surface:
            raise CaseError(f"string.component[{fills[0]}].length", "fill",
                            "a string that does not reach surface cannot have a fill length")
        if fixed > available + 1e-6:
            raise CaseError("string.component", f"{fixed:.2f} m in all",
                            f"the string is longer than the well above the bit "
                            f"({available:.2f} m from {top_md:g} m to the bit at {bit_md:g} m)")
        lengths = [c.length if c.length != "fill" else 0.0 for c in comps]
        if fills:
            lengths[fills[0]] = available - fixed
            if lengths[fills[0]] <= 0:
                raise CaseError(f"string.component[{fills[0]}].length", "fill",
                                "nothing left to fill: the other components already reach surface")
        elif reaches_surface and available - fixed > 1e-3:
            raise CaseError("string.component", f"{fixed:.2f} m in all",
                            f"the string ends {available - fixed:.2f} m below surface; give the top "
                            "component length = \"fill\", or set string.reaches_surface = false "
                            "for a BHA-only model")
        placed, md = [], bit_md
        for k, (c, L) in enumerate(zip(comps, lengths)):
            placed.append(PlacedComponent(k, c, L, md - L, md))
            md -= L
        self.components = tuple(placed)
        self.bit_md = float(bit_md)
        self.top_md = float(md)
        self.reaches_surface = reaches_surface
        self._bottoms = np.array([p.md_bottom for p in placed])
        self._table = self._property_table()

    # ---------------------------------------------------------------- basic geometry
    @property
    def length(self) -> float:
        return self.bit_md - self.top_md

    @property
    def bit(self) -> PlacedComponent | None:
        c = self.components[0]
        return c if c.kind == "bit" else None

    @property
    def boundaries(self) -> np.ndarray:
        """MDs of every component boundary (and stabilizer blade ends), top to bottom."""
        b = [self.top_md] + [p.md_bottom for p in self.components]
        for p in self.components:
            if p.kind == "stabilizer" and p.blade_length is not None and p.blade_length < p.length:
                mid = 0.5 * (p.md_top + p.md_bottom)
                b += [mid - p.blade_length / 2, mid + p.blade_length / 2]
            if p.kind == "motor" and p.bend_position is not None:
                b.append(p.md_bottom - p.bend_position)
        return np.unique(np.round(np.asarray(b), 9))

    def stabilizer_centres(self) -> np.ndarray:
        """MD of the blade centre of each stabilizer, m."""
        return np.array([0.5 * (p.md_top + p.md_bottom) for p in self.components if p.kind == "stabilizer"])

    def component_at(self, md) -> np.ndarray:
        """Index of the component at each MD (boundaries belong to the component below)."""
        md = np.atleast_1d(np.asarray(md, dtype=float))
        bad = (md < self.top_md - 1e-9) | (md > self.bit_md + 1e-9)
        if np.any(bad):
            raise CaseError("md", float(md[bad][0]), f"outside the string {self.top_md:g}–{self.bit_md:g} m")
        # components are stored bit first (deepest first): search on reversed bottoms
        tops = np.array([p.md_top for p in self.components])[::-1]
        j = np.clip(np.searchsorted(tops, md, side="right") - 1, 0, len(self.components) - 1)
        return len(self.components) - 1 - j

    # ---------------------------------------------------------------- properties
    def _property_table(self) -> dict[str, np.ndarray]:
        rows = []
        for p in self.components:
            E, G, rho = p.spec.material
            od, id_ = p.od, p.id
            rows.append(dict(
                od=od, id=id_, contact_od=p.spec.contact_od,
                tool_joint_od=p.tool_joint_od or 0.0,
                area=p.spec.area, inertia=p.spec.inertia, polar=2.0 * p.spec.inertia,
                E=E, G=G, rho=rho, linear_mass=p.spec.computed_linear_mass,
                eccentricity=p.eccentricity,
            ))
        return {k: np.array([r[k] for r in rows]) for k in rows[0]}

    def at(self, md) -> StringProps:
        """Section properties at measured depths ``md`` (m)."""
        i = self.component_at(md)
        return StringProps(**{k: v[i] for k, v in self._table.items()}, component=i)

    def buoyed_weight(self, md, mud_density: float, g: float = 9.80665) -> np.ndarray:
        """Buoyed weight per length (N/m): m' g (1 − ρ_mud / ρ_steel), closed-ended pipe
        with mud inside and out (the Archimedes factor of the material)."""
        p = self.at(md)
        return p.linear_mass * g * (1.0 - mud_density / p.rho)

    def check_fits(self, hole, tol: float = 1e-6) -> None:
        """Raise :class:`CaseError` if any component's contact diameter exceeds the hole."""
        for p in self.components:
            md = np.linspace(p.md_top, p.md_bottom, 5)
            d = hole.diameter_at(md)
            k = int(np.argmin(d))
            if p.spec.contact_od > d[k] + tol:
                what = {"stabilizer": "blade_od", "bit": "od"}.get(p.kind, "tool_joint_od" if p.tool_joint_od else "od")
                raise CaseError(f"string.component[{p.index}].{what}", round(p.spec.contact_od, 6),
                                f"the {p.label()} ({p.spec.contact_od * 1000:.1f} mm) is larger than the hole "
                                f"it runs in ({d[k] * 1000:.1f} mm at MD {md[k]:.1f} m)")

    def summary(self) -> list[dict]:
        """One row per component, engineering units (mm, m, kg/m)."""
        out = []
        for p in self.components:
            out.append({
                "#": p.index, "component": p.label(), "kind": p.kind,
                "od_mm": p.od * 1e3, "id_mm": p.id * 1e3, "contact_od_mm": p.spec.contact_od * 1e3,
                "length_m": p.length, "md_top_m": p.md_top, "md_bottom_m": p.md_bottom,
                "kg_per_m": p.linear_mass,
            })
        return out
