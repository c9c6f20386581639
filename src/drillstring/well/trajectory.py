"""Well trajectory by the minimum-curvature method.

Stations (MD, inclination, azimuth) define a path made of circular arcs, one per station
interval. Positions are in the global frame of the package: X north, Y east, Z = TVD down,
origin at the wellhead (or at a tie-in point).

Singular limits are handled explicitly (after welleng's ``get_rf``):

* zero dogleg: the ratio factor ``RF = 2/β tan(β/2)`` tends to 1 (series used for small β);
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
    """Angle between unit vectors (rad), accurate for small and large angles."""
    chord = np.linalg.norm(t2 - t1, axis=-1)
    return 2.0 * np.arcsin(np.clip(chord / 2.0, 0.0, 1.0))


def _ratio_factor(beta: np.ndarray) -> np.ndarray:
    """Minimum-curvature ratio factor 2/β·tan(β/2), with its series near β = 0."""
    beta = np.asarray(beta, dtype=float)
    out = np.ones_like(beta)
    big = beta > 1e-4
    out[big] = 2.0 / beta[big] * np.tan(beta[big] / 2.0)
    b2 = beta[~big] ** 2
    out[~big] = 1.0 + b2 / 12.0 + b2 * b2 / 120.0
    return out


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
        beta = _dogleg(self._t[:-1], self._t[1:])
        self._beta = beta
        rf = _ratio_factor(beta)
        steps = 0.5 * dmd[:, None] * rf[:, None] * (self._t[:-1] + self._t[1:])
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
        arc = beta > _SMALL_ANGLE
        # slerp weights of the tangent and their integrals (position), with straight-line limit
        w1 = np.where(arc, np.sin((1 - f) * beta) / np.where(arc, np.sin(beta), 1.0), 1 - f)
        w2 = np.where(arc, np.sin(f * beta) / np.where(arc, np.sin(beta), 1.0), f)
        bs = np.where(arc, beta * np.sin(beta), 1.0)
        g1 = np.where(arc, (np.cos((1 - f) * beta) - np.cos(beta)) / bs, f - f * f / 2)
        g2 = np.where(arc, (1 - np.cos(f * beta)) / bs, f * f / 2)
        t = w1[:, None] * t1 + w2[:, None] * t2
        t /= np.linalg.norm(t, axis=1)[:, None]
        xyz = self.xyz[i] + L[:, None] * (g1[:, None] * t1 + g2[:, None] * t2)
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
