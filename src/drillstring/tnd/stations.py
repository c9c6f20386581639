"""Station grid for the soft-string model: geometry and properties per element, as arrays.

A :class:`StationModel` is everything the kernel needs, in plain numpy arrays (SI), so the
physics can be tested without a case file. :func:`build_stations` makes one from a
trajectory, a hole and a string (objects of :mod:`drillstring.well` and
:mod:`drillstring.string`, or anything with the same ``at`` methods).

Stations: every ``spacing`` metres, plus every survey station, hole-section boundary and
string-component boundary, so each element lies on one minimum-curvature arc, in one hole
section and in one component. Element properties are taken at the element midpoint.
"""
from __future__ import annotations

import functools
import logging
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..errors import CaseError

log = logging.getLogger(__name__)

__all__ = ["StationModel", "build_stations", "G"]

G = 9.80665  # m/s^2, standard gravity


class _Props(Protocol):  # what the string's ``at`` returns (see docs/CONTRACT.md)
    od: np.ndarray
    contact_od: np.ndarray
    inertia: np.ndarray
    E: np.ndarray
    rho: np.ndarray
    linear_mass: np.ndarray


@dataclass(frozen=True)
class StationModel:
    """Stations from surface (index 0) to the bit (index n-1) and element properties.

    Station arrays (n,): ``md`` (m), ``tvd`` (m), ``inc`` (rad), ``tangent`` (n, 3).
    Element arrays (n-1,): ``w`` buoyed weight per length (N/m), ``mu`` friction coefficient,
    ``r_torque`` torque radius (m, half the tool-joint / contact OD), ``ei`` bending stiffness
    (N*m^2), ``clearance`` radial clearance of the pipe body in the hole (m), ``build`` build
    rate (rad/m), ``inc_mid`` inclination at the element midpoint (rad).
    """

    md: np.ndarray
    tvd: np.ndarray
    inc: np.ndarray
    tangent: np.ndarray
    w: np.ndarray
    mu: np.ndarray
    r_torque: np.ndarray
    ei: np.ndarray
    clearance: np.ndarray
    build: np.ndarray
    inc_mid: np.ndarray

    @property
    def n_elements(self) -> int:
        return int(self.md.size - 1)

    @property
    def bit_md(self) -> float:
        return float(self.md[-1])

    @property
    def seg_len(self) -> np.ndarray:
        return np.diff(self.md)

    @functools.cached_property
    def kernel_geometry(self) -> tuple[np.ndarray, ...]:
        """What the soft-string recursion needs of the grid, computed once per grid (the arrays
        must not be changed in place after the first evaluation): element length and TVD change
        (m) and :func:`~drillstring.tnd.softstring.element_geometry` (dogleg scale, tangent
        change, unit mean tangent)."""
        from .softstring import element_geometry
        return (np.diff(np.asarray(self.md, dtype=float)), np.diff(np.asarray(self.tvd, dtype=float)),
                *element_geometry(self.tangent))

    @functools.cached_property
    def derived(self) -> dict:
        """Results that depend on the grid and the string but not on the friction (the buckling
        limits per helical model), kept by their users (:func:`~drillstring.tnd.analysis.evaluate`)."""
        return {}

    def with_friction(self, mu) -> "StationModel":
        """A copy with the friction coefficient replaced (scalar or per element)."""
        mu_arr = np.broadcast_to(np.asarray(mu, dtype=float), (self.n_elements,)).copy()
        if np.any(mu_arr < 0) or not np.all(np.isfinite(mu_arr)):
            bad = float(mu_arr[(mu_arr < 0) | ~np.isfinite(mu_arr)][0])
            raise CaseError("friction", bad, "friction coefficient must be a finite number >= 0")
        return _replace(self, mu=mu_arr)

    @classmethod
    def from_arrays(cls, md, inc, azi, tvd, *, w, mu, r_torque, ei=1.0, clearance=0.0) -> "StationModel":
        """Build from station arrays (tests, studies without a case). Scalars broadcast."""
        md = np.asarray(md, dtype=float)
        inc = np.asarray(inc, dtype=float)
        azi = np.asarray(azi, dtype=float)
        ne = md.size - 1
        t = np.column_stack([np.sin(inc) * np.cos(azi), np.sin(inc) * np.sin(azi), np.cos(inc)])
        mid = t[:-1] + t[1:]
        inc_mid = np.arccos(np.clip(mid[:, 2] / np.linalg.norm(mid, axis=1), -1.0, 1.0))

        def b(a):
            return np.broadcast_to(np.asarray(a, dtype=float), (ne,)).copy()

        model = cls(md, np.asarray(tvd, dtype=float), inc, t, b(w), b(0.0), b(r_torque), b(ei),
                    b(clearance), np.diff(inc) / np.diff(md), inc_mid)
        return model.with_friction(mu)


def _replace(model: StationModel, **changes) -> StationModel:
    fields = {k: getattr(model, k) for k in model.__dataclass_fields__}
    fields.update(changes)
    out = StationModel(**fields)
    if set(changes) <= {"mu"}:      # same grid and string: what was derived from them still holds
        for key in ("kernel_geometry", "derived"):
            if key in model.__dict__:
                out.__dict__[key] = model.__dict__[key]
    return out


def _grid(top: float, bottom: float, spacing: float, breaks) -> np.ndarray:
    n = max(1, int(np.ceil((bottom - top) / spacing - 1e-9)))
    pts = [np.linspace(top, bottom, n + 1)]
    for b in breaks:
        b = np.asarray(b, dtype=float).ravel()
        pts.append(b[(b > top) & (b < bottom)])
    md = np.unique(np.concatenate(pts))
    # merge points closer than 1 mm (a break next to a grid point): keep the shallower one
    keep = np.concatenate([[True], np.diff(md) > 1e-3])
    md = md[keep]
    md[-1] = bottom
    return md


def build_stations(trajectory, hole, string, *, bit_md: float | None = None, mud_density: float = 0.0,
                   spacing: float = 1.0, g: float = G, string_bit_md: float | None = None,
                   string_top_md: float | None = None, string_breaks=(),
                   reaches_surface: bool = True) -> StationModel:
    """Stations from surface to the bit with the string's and hole's properties.

    Parameters
    ----------
    trajectory:
        :class:`~drillstring.well.trajectory.Trajectory` (``md``, ``at(md)``).
    hole:
        :class:`~drillstring.well.hole.Hole` (``at(md)`` with ``.diameter``, ``.friction``).
    string:
        An object whose ``at(md)`` gives string properties (``od``, ``contact_od``, ``inertia``,
        ``E``, ``rho``, ``linear_mass``) for the string positioned with its bit at
        ``string_bit_md`` and its top at ``string_top_md``.
    bit_md:
        Bit depth of this evaluation (m); defaults to ``string_bit_md``. A shallower bit
        means the string is run in: it keeps its BHA at the bottom and loses pipe at the top.
        Where the string is too short to reach surface its top component is extended.
    mud_density:
        kg/m^3 (0 for gas drilling).
    spacing:
        Nominal station spacing (m).
    string_breaks:
        MDs of the component boundaries of the string as positioned (shifted with the bit).
    reaches_surface:
        False for a BHA-only string: the stations then start at the string's top (shifted with
        the bit) instead of the top of the well, and the "hook load" is the force at that top.
    """
    if string_bit_md is None:
        string_bit_md = float(getattr(string, "bit_md"))
    if string_top_md is None:
        string_top_md = string_bit_md - float(getattr(string, "length"))
    if bit_md is None:
        bit_md = string_bit_md
    top = float(trajectory.md[0])
    td = float(trajectory.md[-1])
    if not np.isfinite(bit_md) or bit_md <= top:
        raise CaseError("bit_depth", bit_md, f"bit depth must be deeper than the top of the well ({top:g} m)")
    if bit_md > td + 1e-6:
        raise CaseError("bit_depth", bit_md, f"bit depth must not exceed the well's TD {td:g} m")
    if spacing <= 0 or not np.isfinite(spacing):
        raise CaseError("spacing", spacing, "station spacing must be a number > 0 m")
    if mud_density < 0 or not np.isfinite(mud_density):
        raise CaseError("mud.density", mud_density, "mud density must be >= 0 kg/m3")
    bit_md = min(float(bit_md), td)
    shift = string_bit_md - bit_md  # position on the string as placed in the case
    if not reaches_surface:
        top = max(top, string_top_md - shift)
    breaks = [trajectory.md, hole.boundaries() if hasattr(hole, "boundaries") else (),
              np.asarray(string_breaks, dtype=float) - shift]
    md = _grid(top, bit_md, spacing, breaks)
    pts = trajectory.at(md)
    mid = 0.5 * (md[:-1] + md[1:])
    pmid = trajectory.at(mid)
    s_md = np.clip(mid + shift, string_top_md, string_bit_md)
    p = string.at(s_md)
    h = hole.at(mid)
    rho = np.asarray(p.rho, dtype=float)
    w = np.asarray(p.linear_mass, dtype=float) * g * (1.0 - mud_density / rho)
    if np.any(w <= 0):
        k = int(np.flatnonzero(w <= 0)[0])
        raise CaseError("mud.density", mud_density,
                        f"mud density must be below the string's density ({rho[k]:g} kg/m3) for a soft-string model")
    od = np.asarray(p.od, dtype=float)
    contact = np.asarray(p.contact_od, dtype=float)
    model = StationModel(
        md=md, tvd=pts.xyz[:, 2].copy(), inc=pts.inc.copy(), tangent=pts.tangent.copy(),
        w=w, mu=np.asarray(h.friction, dtype=float).copy(), r_torque=0.5 * np.maximum(contact, od),
        ei=np.asarray(p.E, dtype=float) * np.asarray(p.inertia, dtype=float),
        clearance=0.5 * (np.asarray(h.diameter, dtype=float) - od),
        build=np.diff(pts.inc) / np.diff(md), inc_mid=pmid.inc.copy())
    log.debug("soft-string stations: %d, bit at %.1f m (string shifted %.1f m)", md.size, bit_md, shift)
    return model
