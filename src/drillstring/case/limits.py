"""Plausibility limits of every numeric field of a case.

A unit-less number in a case file is SI, so ``diameter = 152.4`` is a 152 m hole and
``wob = 30`` is 30 N; both are valid numbers and neither is a drilling case. Each field has a
range that any real well, string or run lies well inside; a value outside is refused with a
:class:`LimitError` naming the field, the value as written, its SI reading and the range (in the
user's unit when the value carried one; :func:`in_user_units`, used by the case loader).

The ranges are deliberately wide (a 36 in conductor, a 12 km extended-reach well, a 1 500 rpm
turbodrill, short-radius builds of 120°/30 m are all inside): they catch a missing or wrong unit,
not an unusual design.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ..errors import CaseError
from ..units import parse_quantity

__all__ = ["LIMITS", "Limit", "LimitError", "check_limits", "check_derived", "in_user_units"]

DEG = math.pi / 180.0
MAX_MD = 20_000.0          # m: the longest wells drilled are ~15 km MD
MAX_DLS = 120 * DEG / 30   # rad/m: short-radius drilling builds at up to ~100°/30 m


@dataclass(frozen=True)
class Limit:
    """Allowed range ``lo``–``hi`` (SI) of a field of physical ``kind``, shown in ``unit``
    (``scale`` SI per display unit). ``zero_ok``: 0 is allowed besides the range (WOB off bottom)."""

    kind: str
    lo: float
    hi: float
    unit: str
    scale: float
    zero_ok: bool = False

    def contains(self, v: float) -> bool:
        return math.isfinite(v) and (self.lo <= v <= self.hi or (self.zero_ok and v == 0.0))

    def text(self, unit: str | None = None, scale: float | None = None) -> str:
        unit, scale = (self.unit, self.scale) if unit is None else (unit, scale)
        r = f"{self.lo / scale:.6g}–{self.hi / scale:.6g}{' ' + unit if unit else ''}"
        return f"0 or {r}" if self.zero_ok else r


def _L(lo, hi, unit="m", scale=1.0, kind="length", zero_ok=False):
    return Limit(kind, lo, hi, unit, scale, zero_ok)


_MD = _L(0.0, MAX_MD)
_POS = _L(-MAX_MD, MAX_MD)
_AZI = _L(-720 * DEG, 720 * DEG, "deg", DEG, "angle")
_DLS = _L(-MAX_DLS, MAX_DLS, "deg/30 m", DEG / 30, "curvature")
_DIAM = _L(0.01, 1.5, "mm", 1e-3)
_ELEM = _L(0.01, 200.0)

#: Generic field path (list indices as ``[]``) → its limit.
LIMITS: dict[str, Limit] = {
    "g": _L(0.1, 30.0, "m/s2", 1.0, "acceleration"),
    "well.tie_in.tvd": _POS, "well.tie_in.north": _POS, "well.tie_in.east": _POS,
    "well.plan.azimuth": _AZI,
    "well.plan.station_step": _L(0.1, 1000.0),
    "well.plan.td": _L(1.0, MAX_MD),
    "well.plan.segment[].length": _MD, "well.plan.segment[].to_md": _MD,
    "well.plan.segment[].build_rate": _DLS, "well.plan.segment[].turn_rate": _DLS,
    # inclinations: the plan and the trajectory check 0–180° themselves
    "well.plan.segment[].to_azi": _AZI,
    "well.survey[].md": _MD, "well.survey[].azi": _AZI,
    "hole[].md_top": _MD, "hole[].md_bottom": _MD,
    "hole[].diameter": _L(0.025, 2.0, "mm", 1e-3),
    "hole[].contact_stiffness": _L(1e3, 1e12, "N/m", 1.0, "stiffness"),
    "mud.added_mass_coefficient": _L(0.0, 10.0, "", 1.0, "dimensionless"),
    "mud.drag_coefficient": _L(0.0, 10.0, "", 1.0, "dimensionless"),
    "string.component[].od": _DIAM,
    "string.component[].id": _L(0.0, 1.5, "mm", 1e-3),
    "string.component[].length": _MD,
    "string.component[].E": _L(1e9, 1e12, "GPa", 1e9, "pressure"),
    "string.component[].G": _L(1e8, 5e11, "GPa", 1e9, "pressure"),
    "string.component[].rho": _L(500.0, 25_000.0, "kg/m3", 1.0, "density"),
    "string.component[].linear_mass": _L(0.1, 10_000.0, "kg/m", 1.0, "linear_mass"),
    "string.component[].eccentricity": _L(0.0, 0.5, "mm", 1e-3),
    "string.component[].tool_joint_od": _DIAM,
    "string.component[].tool_joint_id": _L(0.0, 1.5, "mm", 1e-3),
    "string.component[].tool_joint_length": _L(0.01, 20.0),
    "string.component[].joint_length": _L(0.1, 100.0),
    "string.component[].blade_od": _L(0.01, 2.0, "mm", 1e-3),
    "string.component[].blade_length": _L(0.0, 20.0),
    "string.component[].bend_position": _L(0.0, 100.0),
    # a PDM's rotor speed per volume of mud, rad/m³ (real motors 0.013–1.3 rev/L); "dimensionless"
    # kind: units.py has no volume-rate kinds, and in_user_units must not be handed an unknown one
    "string.component[].speed_ratio": _L(1e-3 * 2e3 * math.pi, 20 * 2e3 * math.pi, "rev/L", 2e3 * math.pi,
                                         "dimensionless"),      # 0.001–20 rev/L (1 rev/L = 2000π rad/m³)
    "string.component[].motor_speed": _L(0.0, 1500 * math.pi / 30, "rpm", math.pi / 30, "angular_velocity"),
    "operation.flow_rate": _L(0.0, 0.2, "L/s", 1e-3, "dimensionless"),
    "operation.wob": _L(100.0, 5e6, "kN", 1e3, "force", zero_ok=True),
    "operation.rpm": _L(-1500 * math.pi / 30, 1500 * math.pi / 30, "rpm", math.pi / 30, "angular_velocity"),
    "operation.hook_speed": _L(-10.0, 10.0, "m/s", 1.0, "velocity"),
    "operation.torque_on_bit": _L(0.0, 2e5, "kN*m", 1e3, "torque"),
    "operation.bit_depth": _MD,
    "mesh.element_length": _ELEM, "mesh.bha_element_length": _ELEM,
    "mesh.zone[].md_top": _MD, "mesh.zone[].md_bottom": _MD, "mesh.zone[].element_length": _ELEM,
}

#: Fields of the open ``[simulation]`` table checked here too (its own model validates the rest).
SIMULATION_LIMITS: dict[str, Limit] = {
    "dt": _L(1e-7, 1.0, "ms", 1e-3, "time"),
    "duration": _L(1e-6, 1e6, "s", 1.0, "time"),
}


class LimitError(CaseError):
    """A value outside its plausibility range (see the module docstring)."""

    def __init__(self, field: str, value: object, allowed: str, file: str | None = None,
                 limit: Limit | None = None, si: float | None = None):
        self.limit, self.si = limit, si
        super().__init__(field, value, allowed, file)

    def with_file(self, file: str) -> "LimitError":
        return LimitError(self.field, self.value, self.allowed, file, self.limit, self.si)


def _why(limit: Limit, si: float) -> str:
    shown = f"{si / limit.scale:.6g}{' ' + limit.unit if limit.unit else ''}"
    return f"{shown} is outside the plausible range {limit.text()}"


def _error(field: str, si: float, limit: Limit) -> LimitError:
    return LimitError(field, si, _why(limit, si), limit=limit, si=si)


_GENERIC = re.compile(r"\[\d+\]")


def _walk(obj, path: str):
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _walk(v, f"{path}.{k}" if path else str(k))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _walk(v, f"{path}[{i}]")
    elif isinstance(obj, float) or (isinstance(obj, int) and not isinstance(obj, bool)):
        yield path, float(obj)


def check_limits(case) -> None:
    """Raise :class:`LimitError` for the first numeric field of ``case`` outside its range."""
    data = case.model_dump(by_alias=True, exclude={"lumped", "simulation", "torsion"})
    for path, v in _walk(data, ""):
        limit = LIMITS.get(_GENERIC.sub("[]", path))
        if limit is not None and not limit.contains(v):
            raise _error(path, v, limit)
    sim = case.simulation
    if isinstance(sim, dict):
        for key, limit in SIMULATION_LIMITS.items():
            raw = sim.get(key)
            if raw is None or isinstance(raw, bool):
                continue
            try:
                v = parse_quantity(raw, limit.kind, field=f"simulation.{key}")
            except CaseError:
                continue        # the simulation table's own model reports a bad unit
            if not limit.contains(v):
                raise LimitError(f"simulation.{key}", raw, _why(limit, v), limit=limit, si=v)


def check_derived(case) -> None:
    """Limits that need the built objects: survey depths and dogleg severity, and a mass
    eccentricity no larger than the radial clearance of its component in the hole."""
    traj = case.trajectory()
    if traj.md.max() > MAX_MD:
        k = int(np.argmax(traj.md))
        raise _error(f"well (station {k}).md", float(traj.md[k]), _MD)
    if np.any(np.abs(traj.azi) > 720 * DEG):
        k = int(np.argmax(np.abs(traj.azi)))
        raise _error(f"well (station {k}).azi", float(traj.azi[k]), _AZI)
    if traj.dls.size and traj.dls.max() > MAX_DLS * (1 + 1e-9):
        k = int(np.argmax(traj.dls))
        raise LimitError(f"well (stations {k - 1}–{k})", f"DLS {traj.dls_deg_per_30m[k]:.4g} deg/30 m",
                         f"dogleg severity above the plausible {MAX_DLS / (DEG / 30):g} deg/30 m")
    ds = case.drillstring()
    hole = case.hole()
    for k, c in enumerate(ds.components):
        e = float(c.eccentricity)
        if e <= 0:
            continue
        md = np.linspace(c.md_top, c.md_bottom, 5)
        clearance = float(np.min(hole.at(md).diameter) - c.contact_od) / 2
        if e > max(clearance, 0.0):
            raise LimitError(f"string.component[{k}].eccentricity", e,
                             f"{e * 1e3:.4g} mm is larger than the radial clearance of the component "
                             f"in the hole ({clearance * 1e3:.4g} mm)")


_LEADING_NUMBER = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*")


def in_user_units(exc: CaseError, raw: object) -> CaseError:
    """``exc`` (a :class:`LimitError`) restated with the value as the user wrote it and the
    range in the user's unit; a bare number is said to be SI."""
    if not isinstance(exc, LimitError) or exc.limit is None or raw is None:
        return exc
    lim = exc.limit
    if isinstance(raw, (int, float)) and not isinstance(raw, bool):
        si_unit = {"length": "m", "force": "N", "angle": "rad", "angular_velocity": "rad/s", "curvature": "rad/m",
                   "time": "s", "velocity": "m/s", "pressure": "Pa", "torque": "N*m", "stiffness": "N/m",
                   "density": "kg/m3", "linear_mass": "kg/m", "acceleration": "m/s2"}.get(lim.kind, "")
        note = f" (a bare number is SI: {raw:g} {si_unit})" if si_unit else ""
        return CaseError(exc.field, raw, f"{_why(lim, exc.si)}{note}; write the value with its unit, "
                                         f"e.g. '{exc.si / lim.scale:g} {lim.unit}'" if si_unit and lim.unit
                         else f"{_why(lim, exc.si)}{note}", file=exc.file)
    if isinstance(raw, str):
        unit = _LEADING_NUMBER.sub("", raw, count=1).strip()
        if unit and unit != lim.unit:
            try:
                scale = parse_quantity(f"1 {unit}", lim.kind)
            except CaseError:
                scale = None
            if scale:
                return CaseError(exc.field, raw, f"outside the plausible range {lim.text(unit, scale)} "
                                                 f"({lim.text()})", file=exc.file)
        return CaseError(exc.field, raw, f"outside the plausible range {lim.text()}", file=exc.file)
    return exc
