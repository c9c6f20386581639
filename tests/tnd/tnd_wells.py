"""Analytic well geometries for the T&D tests (exact circular arcs, no survey code needed)."""
from __future__ import annotations

import numpy as np

# README section 2 reference well and string
G = 9.80665
OD, ID = 0.1270, 0.10861
RHO_STEEL, RHO_MUD = 7850.0, 1200.0
AREA = np.pi / 4.0 * (OD**2 - ID**2)
W_BUOYED = RHO_STEEL * AREA * G * (1.0 - RHO_MUD / RHO_STEEL)   # 221.92 N/m per the README
BUILD = np.radians(3.0) / 30.0                                  # 3 deg/30 m in rad/m
RADIUS = 1.0 / BUILD                                            # 572.96 m


def tangent(inc: np.ndarray, azi: np.ndarray) -> np.ndarray:
    """Unit tangents [N, E, TVD] from inclination and azimuth (rad)."""
    return np.column_stack([np.sin(inc) * np.cos(azi), np.sin(inc) * np.sin(azi), np.cos(inc)])


def jbuild_well(ds: float, kop: float = 1000.0, radius: float = RADIUS, hold: float = 1000.0,
                inc_end: float = np.pi / 2, azi: float = 0.0):
    """Vertical to ``kop``, constant-radius build to ``inc_end``, hold ``hold`` m; stations ~``ds``.

    Returns md, inc, azi, tvd arrays (exact arc geometry). Section ends are stations.
    """
    l_build = radius * inc_end
    ends = [0.0, kop, kop + l_build, kop + l_build + hold]
    md = [0.0]
    for a, b in zip(ends[:-1], ends[1:]):
        if b > a:
            n = max(1, int(np.ceil((b - a) / ds - 1e-9)))
            md.extend(np.linspace(a, b, n + 1)[1:])
    md = np.array(md)
    s_b = np.clip(md - kop, 0.0, l_build)
    inc = s_b / radius
    tvd = np.minimum(md, kop) + radius * np.sin(inc) + np.maximum(md - kop - l_build, 0.0) * np.cos(inc_end)
    return md, inc, np.full_like(md, azi), tvd
