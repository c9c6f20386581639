"""The sea as one object: fluid velocity and acceleration at any elevation and time, wind above.

:class:`Sea` gives, at elevations z (m, 0 at the still-water level, up positive) and time t,
the horizontal velocity and acceleration of the water (waves + current) as (…, 2) arrays in
(north, east), and the wind speed above the water line; :func:`sea_from_spec` builds it from
the ``[sea]`` table. The wave kinematics are taken at the riser's mean position x = 0: the
riser moves a few metres at most, against wavelengths of 14 m and more, and the phase error
k·Δx this makes is stated where it matters (the physical mode's README numbers).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import CaseError
from .loads import Current
from .spec import SeaSpec
from .waves import AiryWave, CalmSea, IrregularSea, StreamWave, wavenumber


@dataclass(frozen=True)
class Sea:
    """Water column of depth ``depth`` (m) and density ``density`` (kg/m³)."""

    depth: float
    density: float
    direction: float
    wave: object
    current: Current
    wind_speed: float = 0.0

    @property
    def unit(self) -> np.ndarray:
        """Horizontal unit vector (north, east) the sea travels towards."""
        return np.array([np.cos(self.direction), np.sin(self.direction)])

    def water(self, z, t):
        """(u (…,2) m/s, u̇ (…,2) m/s²) of the water at elevations z; zero above the surface."""
        z = np.asarray(z, float)
        u, ud = self.wave.kinematics(np.zeros_like(z), z, t)
        u = u + self.current.speed(z) * (z <= self.wave.elevation(np.zeros_like(z), t))
        return u[..., None] * self.unit, ud[..., None] * self.unit


def sea_from_spec(spec: SeaSpec, g: float) -> Sea:
    """Build the :class:`Sea` of a validated ``[sea]`` table (CaseError on bad values)."""
    h = spec.water_depth
    if not h > 0:
        raise CaseError("sea.water_depth", h, "a depth > 0 m")
    if not spec.density > 0:
        raise CaseError("sea.density", spec.density, "a sea-water density > 0 kg/m3")
    w = spec.wave
    if w.model != "none" and w.length is not None:
        L = 2 * np.pi / wavenumber(2 * np.pi / w.period, h, g)
        if abs(w.length - L) > 0.01 * L:
            raise CaseError("sea.wave.length", w.length,
                            f"the wavelength of a {w.period:g} s wave in {h:g} m of water, {L:.3f} m by the "
                            "dispersion relation (omit wave.length: it follows from the period)")
    if w.model == "none" or w.height == 0.0:
        wave = CalmSea()
    elif w.model == "airy":
        wave = AiryWave(w.height, w.period, h, g=g)
    elif w.model == "stream":
        wave = StreamWave(w.height, w.period, h, order=w.order, g=g)
    else:
        wave = IrregularSea(w.height, w.period, w.gamma, h, n=w.components, seed=w.seed, g=g)
    c = spec.current
    cur = Current(c.surface, c.seabed, c.profile, h, c.exponent)
    return Sea(h, spec.density, spec.direction, wave, cur, spec.wind.speed)


__all__ = ["Sea", "sea_from_spec"]
