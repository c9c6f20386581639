"""Well trajectory by the minimum-curvature method.

Stations (MD, inclination, azimuth) define a path made of circular arcs, one per station
interval. Positions are in the global frame of the package: X north, Y east, Z = TVD down,
origin at the wellhead (or at a tie-in point).

Singular limits are handled explicitly (after welleng's ``get_rf``):

* zero dogleg: the ratio factor ``RF = 2/β tan(β/2)`` tends to 1 (series used for small β);
* dogleg near 180°: the classic forms lose everything there (β = 2 asin(|t₂−t₁|/2) rounds to π
  when |t₂−t₁|/2 rounds to 1, and tan(β/2) then blows up: at 179.9999999° a 30 m step came out
  2.7e8 m long). Here β = 2 atan2(|t₂−t₁|, |t₂+t₁|), accurate at every angle, and the step is
  written without tan: ``Δx = L (2 sin(β/2)/β) m``, with ``2 sin(β/2) = |t₂−t₁|`` and the unit
  chord direction ``m = (t₁+t₂)/|t₁+t₂|`` (the same as ``L RF (t₁+t₂)/2``, rearranged). Points
  inside an arc rotate t₁ towards the in-plane normal ``p = cos(β/2) d + sin(β/2) m``
  (``d = (t₂−t₁)/|t₂−t₁|``), well conditioned at both ends. Near 180° the chord direction ``m``
  is only as good as the survey's own angles allow (an error of ε in a tangent turns ``m`` by
  ~ε/|t₁+t₂|): that is the survey's conditioning, not the formula's;
* exactly reversed tangents (β = 180°, |t₁+t₂| = 0 to rounding): the minimum-curvature arc is
  not unique (any half circle through the two stations' plane bundle), so the trajectory
  refuses the survey with a :class:`~drillstring.errors.CaseError` naming the station;
* vertical hole: the high-side vector is taken along the station azimuth, which is the limit
  of the inclined formula as inclination → 0 (north for the azimuth 0 that surveys give there);
* azimuth wrapping through north: every quantity is computed from unit tangent vectors, so
  352° → 2° is a 10° turn, never 350°. Turn rates wrap the difference into (−180°, 180°].

Local frame at any MD: tangent ``t`` (down-hole), high side ``h`` (⊥ t, pointing up out of
the low side), right side ``r = t × h``.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from ..errors import CaseError

log = logging.getLogger(__name__)

__all__ = ["Trajectory", "WellPoints", "tangent_vectors", "high_side_vectors", "RAD_PER_M_TO_DEG_PER_30M"]

#: Multiply a curvature in rad/m by this to get °/30 m.
RAD_PER_M_TO_DEG_PER_30M = 180.0 / np.pi * 30.0

_SMALL_ANGLE = 1e-7  # rad; below this an arc is treated as straight (series expansions)


def tangent_vectors(inc: np.ndarray, azi: np.ndarray) -> np.ndarray:
    """Unit tangents (n, 3) in [N, E, TVD] from inclination and azimuth (rad)."""
    inc = np.asarray(inc, dtype=float)
    azi = np.asarray(azi, dtype=float)
    s = np.sin(inc)
    return np.stack([s * np.cos(azi), s * np.sin(azi), np.cos(inc)], axis=-1)


def high_side_vectors(inc: np.ndarray, azi: np.ndarray) -> np.ndarray:
    """High-side unit vectors (n, 3): ∂t/∂inc, which in vertical hole lies along the azimuth."""
    inc = np.asarray(inc, dtype=float)
    azi = np.asarray(azi, dtype=float)
    c = np.cos(inc)
    return np.stack([c * np.cos(azi), c * np.sin(azi), -np.sin(inc)], axis=-1)


def _dogleg(t1: np.ndarray, t2: np.ndarray) -> np.ndarray:
    """Angle between unit vectors (rad), 2 atan2(|t2 − t1|, |t2 + t1|): accurate from 0 to π."""
    return 2.0 * np.arctan2(np.linalg.norm(t2 - t1, axis=-1), np.linalg.norm(t2 + t1, axis=-1))


def _ratio_factor(beta: np.ndarray) -> np.ndarray:
    """Minimum-curvature ratio factor 2/β·tan(β/2), with its series near β = 0 (infinite at π:
    positions use :func:`_chord_factor` instead)."""
    beta = np.asarray(beta, dtype=float)
    out = np.ones_like(beta)
    big = beta > 1e-4
    out[big] = 2.0 / beta[big] * np.tan(beta[big] / 2.0)
    b2 = beta[~big] ** 2
    out[~big] = 1.0 + b2 / 12.0 + b2 * b2 / 120.0
    return out


def _chord_factor(beta: np.ndarray) -> np.ndarray:
    """Chord over arc length of a circular arc of angle β: 2 sin(β/2)/β (1 at β = 0, 2/π at π)."""
    beta = np.asarray(beta, dtype=float)
    out = np.ones_like(beta)
    big = beta > 1e-4
    out[big] = 2.0 * np.sin(beta[big] / 2.0) / beta[big]
    b2 = beta[~big] ** 2
    out[~big] = 1.0 - b2 / 24.0 + b2 * b2 / 1920.0     # series, error < β⁶/3e5
    return out


#: |t₁ + t₂| below this (rounding of unit vectors, a few ulps) is an exactly reversed leg
_REVERSED = 64 * np.finfo(float).eps


def _arc_basis(t1: np.ndarray, t2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit chord direction m = (t1+t2)/|t1+t2| and the unit normal p ⊥ t1 in the arc's plane
    (towards t2), both well conditioned at any dogleg short of exact reversal (module docstring).
    Where the tangents are equal (no plane) p is returned as 0."""
    s = t1 + t2
    d = t2 - t1
    ns = np.linalg.norm(s, axis=-1)
    nd = np.linalg.norm(d, axis=-1)
    m = s / np.where(ns > 0, ns, 1.0)[..., None]
    dh = d / np.where(nd > 0, nd, 1.0)[..., None]
    half = np.arctan2(nd, ns)           # β/2
    p = np.cos(half)[..., None] * dh + np.sin(half)[..., None] * m
    # remove the rounding left along t1 and renormalize (|p| = 1 to rounding already)
    p = p - np.sum(p * t1, axis=-1)[..., None] * t1
    npn = np.linalg.norm(p, axis=-1)
    p = np.where((nd > 0)[..., None], p / np.where(npn > 0, npn, 1.0)[..., None], 0.0)
    return m, p


@dataclass(frozen=True)
class WellPoints:
    """The well path evaluated at a set of measured depths (all arrays, SI).

    Attributes: ``md`` (n,) m; ``inc``, ``azi`` (n,) rad; ``xyz`` (n, 3) m [N, E, TVD];
    ``tangent``, ``high_side``, ``right_side`` (n, 3) unit vectors; ``curvature`` (n,) rad/m.
    """

    md: np.ndarray
    inc: np.ndarray
    azi: np.ndarray
    xyz: np.ndarray
    tangent: np.ndarray
    high_side: np.ndarray
    right_side: np.ndarray
    curvature: np.ndarray

    @property
    def frames(self) -> np.ndarray:
        """Local frames (n, 3, 3): rows are t, h, r in global coordinates."""
        return np.stack([self.tangent, self.high_side, self.right_side], axis=1)


class Trajectory:
    """A surveyed well path (minimum curvature).

    Parameters
    ----------
    md, inc, azi:
        Survey stations: measured depth (m, strictly increasing), inclination (rad, 0–π) and
        azimuth (rad, any value; taken modulo 2π).
    tie_in:
        Position [N, E, TVD] (m) of the first station; the wellhead ``(0, 0, 0)`` by default,
        or e.g. the kick-off point of a sidetrack.
    """

    def __init__(self, md, inc, azi, tie_in=(0.0, 0.0, 0.0), *, field: str = "survey"):
        md = np.asarray(md, dtype=float).ravel()
        inc = np.asarray(inc, dtype=float).ravel()
        azi = np.asarray(azi, dtype=float).ravel()
        _validate_stations(md, inc, azi, field)
        self.md = md
        self.inc = inc
        self.azi = np.mod(azi, 2.0 * np.pi)
        self._t = tangent_vectors(inc, azi)
        self._h = high_side_vectors(inc, azi)
        dmd = np.diff(md)
        t1, t2 = self._t[:-1], self._t[1:]
        beta = _dogleg(t1, t2)
        reversed_ = np.linalg.norm(t1 + t2, axis=1) <= _REVERSED
        if np.any(reversed_):
            k = int(np.flatnonzero(reversed_)[0]) + 1
            raise CaseError(f"{field}[{k}]", f"inc {np.degrees(inc[k]):g}°, azi {np.degrees(azi[k]):g}° after "
                            f"inc {np.degrees(inc[k - 1]):g}°, azi {np.degrees(azi[k - 1]):g}°",
                            "a dogleg below 180° between consecutive stations: an exactly reversed leg "
                            "has no unique minimum-curvature arc; add the station between them")
        self._beta = beta
        self._m, self._p = _arc_basis(t1, t2)
        # L·(2 sin(β/2)/β)·m, i.e. L·RF·(t1+t2)/2 written without tan(β/2) (module docstring)
        steps = dmd[:, None] * _chord_factor(beta)[:, None] * self._m
        xyz = np.empty((md.size, 3))
        xyz[0] = np.asarray(tie_in, dtype=float)
        xyz[1:] = xyz[0] + np.cumsum(steps, axis=0)
        self.xyz = xyz
        self.dls = np.concatenate([[0.0], beta / dmd])  # rad/m, per interval ending at station
        self.build_rate = np.concatenate([[0.0], np.diff(inc) / dmd])
        dazi = np.angle(np.exp(1j * np.diff(self.azi)))  # wrapped into (−π, π]
        # turn rate is meaningless where the hole is vertical at both ends
        self.turn_rate = np.concatenate([[0.0], np.where((inc[:-1] > 0) | (inc[1:] > 0), dazi / dmd, 0.0)])

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_degrees(cls, md, inc_deg, azi_deg, tie_in=(0.0, 0.0, 0.0)) -> "Trajectory":
        """Build from MD (m) and angles in degrees."""
        return cls(md, np.radians(inc_deg), np.radians(azi_deg), tie_in)

    # ------------------------------------------------------------------ station data
    @property
    def north(self) -> np.ndarray:
        return self.xyz[:, 0]

    @property
    def east(self) -> np.ndarray:
        return self.xyz[:, 1]

    @property
    def tvd(self) -> np.ndarray:
        return self.xyz[:, 2]

    @property
    def td(self) -> float:
        """Total (last station) measured depth, m."""
        return float(self.md[-1])

    @property
    def top(self) -> float:
        """Measured depth of the first station, m."""
        return float(self.md[0])

    @property
    def dls_deg_per_30m(self) -> np.ndarray:
        return self.dls * RAD_PER_M_TO_DEG_PER_30M

    def vertical_section(self, azimuth: float | None = None) -> np.ndarray:
        """Horizontal displacement projected on ``azimuth`` (rad; default: azimuth to TD), m."""
        if azimuth is None:
            azimuth = float(np.arctan2(self.east[-1] - self.east[0], self.north[-1] - self.north[0]))
        return (self.north - self.north[0]) * np.cos(azimuth) + (self.east - self.east[0]) * np.sin(azimuth)

    # ------------------------------------------------------------------ interpolation
    def _locate(self, md: np.ndarray, field: str) -> np.ndarray:
        md = np.asarray(md, dtype=float)
        tol = 1e-9 * max(1.0, abs(self.td))
        bad = (md < self.md[0] - tol) | (md > self.md[-1] + tol) | ~np.isfinite(md)
        if np.any(bad):
            value = md[bad].ravel()[0]
            raise CaseError(field, float(value), f"measured depth must lie within the survey, "
                                                 f"{self.md[0]:g}–{self.md[-1]:g} m")
        return np.clip(np.searchsorted(self.md, md, side="right") - 1, 0, self.md.size - 2)

    def at(self, md, *, field: str = "md") -> WellPoints:
        """Evaluate the path at measured depths ``md`` (m) along the minimum-curvature arcs.

        Positions, tangents and frames are exact on each arc (spherical interpolation of the
        tangent, closed-form integral for the position).
        """
        md_arr = np.atleast_1d(np.asarray(md, dtype=float))
        if self.md.size == 1:
            raise CaseError("survey", 1, "at least two survey stations are needed")
        i = self._locate(md_arr, field)
        L = self.md[i + 1] - self.md[i]
        f = (md_arr - self.md[i]) / L
        beta = self._beta[i]
        t1, t2 = self._t[i], self._t[i + 1]
        p = self._p[i]
        arc = beta > _SMALL_ANGLE
        # the tangent turns from t1 towards p by fβ: t = cos(fβ) t1 + sin(fβ) p; its integral
        # (position) is L [sin(fβ)/β t1 + (1 − cos(fβ))/β p], with the straight-line limit
        # (f, f²β/2) below the small angle; no division by sin β, so exact up to 180°
        fb = f * beta
        bb = np.where(arc, beta, 1.0)
        a1 = np.where(arc, np.sin(fb) / bb, f)
        a2 = np.where(arc, 2.0 * np.sin(0.5 * fb) ** 2 / bb, 0.5 * f * f * beta)
        t = np.cos(fb)[:, None] * t1 + np.sin(fb)[:, None] * p
        straight = ~arc
        if np.any(straight):     # β ≈ 0: linear blend of the two tangents (p may be 0)
            tl = (1 - f)[:, None] * t1 + f[:, None] * t2
            t = np.where(straight[:, None], tl, t)
        t /= np.linalg.norm(t, axis=1)[:, None]
        xyz = self.xyz[i] + L[:, None] * (a1[:, None] * t1 + a2[:, None] * p)
        inc = np.arccos(np.clip(t[:, 2], -1.0, 1.0))
        horiz = np.hypot(t[:, 0], t[:, 1])
        vertical = horiz < 1e-12
        # in vertical hole the azimuth of the nearer station gives the high-side reference
        azi_station = np.where(f < 0.5, self.azi[i], self.azi[i + 1])
        azi = np.where(vertical, azi_station, np.mod(np.arctan2(t[:, 1], t[:, 0]), 2 * np.pi))
        h = high_side_vectors(inc, azi)
        # re-orthogonalize against the interpolated tangent (exact already for inclined hole)
        h -= np.sum(h * t, axis=1)[:, None] * t
        h /= np.linalg.norm(h, axis=1)[:, None]
        r = np.cross(t, h)
        curv = self._beta[i] / L
        return WellPoints(md_arr, inc, azi, xyz, t, h, r, curv)

    def curvature_at(self, md) -> np.ndarray:
        """Curvature (rad/m) of the arc containing each MD."""
        md_arr = np.atleast_1d(np.asarray(md, dtype=float))
        i = self._locate(md_arr, "md")
        return self._beta[i] / (self.md[i + 1] - self.md[i])

    def table(self) -> dict[str, np.ndarray]:
        """Station table in engineering units (deg, m, °/30 m)."""
        return {
            "md_m": self.md,
            "inc_deg": np.degrees(self.inc),
            "azi_deg": np.degrees(self.azi),
            "tvd_m": self.tvd,
            "north_m": self.north,
            "east_m": self.east,
            "dls_deg_per_30m": self.dls_deg_per_30m,
            "build_deg_per_30m": self.build_rate * RAD_PER_M_TO_DEG_PER_30M,
            "turn_deg_per_30m": self.turn_rate * RAD_PER_M_TO_DEG_PER_30M,
        }


def _validate_stations(md: np.ndarray, inc: np.ndarray, azi: np.ndarray, field: str) -> None:
    if not (md.size == inc.size == azi.size):
        raise CaseError(field, f"{md.size}/{inc.size}/{azi.size} values",
                        "md, inc and azi must have the same number of stations")
    if md.size < 2:
        raise CaseError(field, int(md.size), "at least two survey stations are needed")
    for name, arr in (("md", md), ("inc", inc), ("azi", azi)):
        if not np.all(np.isfinite(arr)):
            k = int(np.flatnonzero(~np.isfinite(arr))[0])
            raise CaseError(f"{field}[{k}].{name}", float(arr[k]), "must be a finite number")
    dmd = np.diff(md)
    if np.any(dmd <= 0):
        k = int(np.flatnonzero(dmd <= 0)[0]) + 1
        raise CaseError(f"{field}[{k}].md", float(md[k]),
                        f"measured depth must increase from station to station (previous {md[k - 1]:g} m)")
    if np.any(md < 0):
        k = int(np.flatnonzero(md < 0)[0])
        raise CaseError(f"{field}[{k}].md", float(md[k]), "measured depth must be ≥ 0")
    bad = (inc < 0) | (inc > np.pi + 1e-12)
    if np.any(bad):
        k = int(np.flatnonzero(bad)[0])
        raise CaseError(f"{field}[{k}].inc", float(np.degrees(inc[k])), "inclination must be within 0–180°")
