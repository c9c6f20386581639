"""Wave kinematics: linear (Airy) waves, stream-function waves (raschii), a JONSWAP sea.

Coordinates of this module: x (m) horizontal along the direction the wave travels, z (m)
elevation above the still-water level (z = 0 at the surface, z = −h at the seabed), t (s).
Every wave gives the horizontal particle velocity u(x, z, t) (m/s) and acceleration u̇ (m/s²)
along its direction; the riser takes only the horizontal part (a vertical riser sees the
vertical particle motion as an axial load on its end caps, which this model leaves out).

Linear theory (Dean & Dalrymple, *Water Wave Mechanics*, ch. 4): η = (H/2) cos(kx − ωt),
u = (πH/T) cosh k(z + h)/sinh kh · cos(kx − ωt), u̇ = (2π²H/T²) cosh k(z + h)/sinh kh ·
sin(kx − ωt), with k from the dispersion relation ω² = g k tanh kh (:func:`wavenumber`,
solved by Newton to a relative residual below 1e-12). Above the still-water level the
kinematics are held at their z = 0 values up to the crest (constant extrapolation, the usual
engineering choice for linear waves) and are zero above the instantaneous surface.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from ..errors import CaseError
from ..fem.loads import G_ACC

log = logging.getLogger(__name__)

#: Breaking limit of the steepness H/L (Michell 1893: 0.142 ≈ 1/7 in deep water).
BREAKING_STEEPNESS = 1.0 / 7.0


def wavenumber(omega: float, depth: float | None, g: float = G_ACC, rtol: float = 1e-12) -> float:
    """Wavenumber k (rad/m) with ω² = g k tanh(k h); ``depth`` None or inf: deep water (k = ω²/g).

    Newton's method on F(k) = g k tanh(kh) − ω² from the larger of the deep- and shallow-water
    estimates (F is increasing and concave there, so the iterates decrease monotonically to
    the root); stops when |F|/ω² < ``rtol``.
    """
    omega = float(omega)
    if not omega > 0:
        raise CaseError("sea.wave.period", 2 * np.pi / omega if omega else omega, "a period > 0 s")
    k_deep = omega**2 / g
    if depth is None or not np.isfinite(depth):
        return k_deep
    h = float(depth)
    if not h > 0:
        raise CaseError("sea.water_depth", h, "a depth > 0 m")
    k = max(k_deep, omega / np.sqrt(g * h))
    for _ in range(100):
        th = np.tanh(k * h)
        F = g * k * th - omega**2
        if abs(F) <= rtol * omega**2:
            return k
        dF = g * th + g * k * h * (1.0 - th * th)
        k -= F / dF
    raise CaseError("sea.wave", f"ω = {omega:g} rad/s, h = {h:g} m", "a wave whose dispersion relation converges")


def _depth_factor(k, z, h):
    """cosh k(z+h) / sinh kh without overflow (z ≤ 0; deep water: e^{kz})."""
    z = np.minimum(np.asarray(z, float), 0.0)
    if h is None or not np.isfinite(h):
        return np.exp(k * z)
    return (np.exp(k * z) + np.exp(-k * (z + 2.0 * h))) / (1.0 - np.exp(-2.0 * k * h))


def check_steepness(height: float, length: float, field_name: str = "sea.wave.height") -> None:
    """Refuse a wave steeper than breaking, H/L > 1/7."""
    if height / length > BREAKING_STEEPNESS:
        raise CaseError(field_name, height,
                        f"a wave height with H/L <= 1/7 (breaking limit); the wavelength is {length:.3f} m, "
                        f"so H <= {length * BREAKING_STEEPNESS:.3f} m")


@dataclass(frozen=True)
class AiryWave:
    """A linear regular wave: height H (m, crest to trough), period T (s), water depth h (m,
    None for deep water), phase (rad) added to kx − ωt."""

    height: float
    period: float
    depth: float | None = None
    phase: float = 0.0
    g: float = G_ACC
    k: float = field(init=False)

    def __post_init__(self):
        if not self.height >= 0:
            raise CaseError("sea.wave.height", self.height, "a wave height >= 0 m")
        if not self.period > 0:
            raise CaseError("sea.wave.period", self.period, "a period > 0 s")
        object.__setattr__(self, "k", wavenumber(self.omega, self.depth, self.g))
        check_steepness(self.height, self.length)

    @property
    def omega(self) -> float:
        """Angular frequency 2π/T (rad/s)."""
        return 2.0 * np.pi / self.period

    @property
    def length(self) -> float:
        """Wavelength 2π/k (m) from the dispersion relation."""
        return 2.0 * np.pi / self.k

    def elevation(self, x, t):
        """Surface elevation η (m)."""
        return 0.5 * self.height * np.cos(self.k * np.asarray(x, float) - self.omega * t + self.phase)

    def kinematics(self, x, z, t):
        """Horizontal particle velocity u (m/s) and acceleration u̇ (m/s²) at (x, z, t)."""
        x = np.asarray(x, float)
        z = np.asarray(z, float)
        th = self.k * x - self.omega * t + self.phase
        f = _depth_factor(self.k, z, self.depth)
        wet = z <= self.elevation(x, t)
        u = np.where(wet, np.pi * self.height / self.period * f * np.cos(th), 0.0)
        ud = np.where(wet, 2.0 * np.pi**2 * self.height / self.period**2 * f * np.sin(th), 0.0)
        return u, ud


@dataclass(frozen=True)
class StreamWave:
    """A steady nonlinear wave of permanent form: Fenton's stream-function theory (raschii).

    raschii (Landet, https://github.com/TormodLandet/raschii) fits the Rienecker & Fenton (1981)
    Fourier series; ``order`` is its N. In deep water its hyperbolic functions overflow
    (kh > ~700/N), so the fit is made in a computational depth of min(h, L_linear): at one
    wavelength below the surface the linear kinematics have decayed to e^{−2π} = 0.19 % of their
    surface value, the error this truncation can make; below it the kinematics are zero.
    """

    height: float
    period: float
    depth: float | None = None
    order: int = 10
    g: float = G_ACC

    def __post_init__(self):
        import raschii   # optional dependency: only a stream-function sea needs it

        lin = AiryWave(self.height, self.period, self.depth, g=self.g)    # checks H, T, breaking
        hc = lin.length if self.depth is None else min(self.depth, lin.length)
        err, _ = raschii.check_breaking_criteria(self.height, hc, period=self.period)
        if err:
            raise CaseError("sea.wave.height", self.height, f"a wave below the breaking criteria ({err.strip()})")
        w = raschii.FentonWave(height=self.height, depth=hc, period=self.period, N=self.order, g=self.g)
        object.__setattr__(self, "_wave", w)
        object.__setattr__(self, "_hc", hc)
        log.info("stream-function wave: L = %.3f m (linear %.3f m), c = %.3f m/s", w.length, lin.length, w.c)

    @property
    def omega(self) -> float:
        return 2.0 * np.pi / self.period

    @property
    def length(self) -> float:
        """Wavelength of the nonlinear wave (m): longer than the linear one (amplitude dispersion)."""
        return float(self._wave.length)

    def elevation(self, x, t):
        x = np.atleast_1d(np.asarray(x, float))
        return np.asarray(self._wave.surface_elevation(x, t), float) - self._hc

    def kinematics(self, x, z, t):
        """Horizontal u (m/s), u̇ (m/s²) at (x, z, t); zero above the surface and below the fitted depth."""
        x = np.atleast_1d(np.asarray(x, float))
        z = np.atleast_1d(np.asarray(z, float))
        x, z = np.broadcast_arrays(x, z)
        zb = z + self._hc                        # raschii: z from the (computational) bottom
        inside = zb >= 0.0
        zq = np.where(inside, zb, 0.0)
        eta = self.elevation(x, t)
        zq = np.minimum(zq, eta + self._hc)       # at most the surface: raschii's field is wet below it
        vel = np.asarray(self._wave.velocity(x.ravel(), zq.ravel(), t, all_points_wet=True)).reshape(-1, 2)
        acc = np.asarray(self._wave.acceleration(x.ravel(), zq.ravel(), t, all_points_wet=True)).reshape(-1, 2)
        wet = inside.ravel() & (z.ravel() <= eta.ravel())
        return (np.where(wet, vel[:, 0], 0.0).reshape(z.shape), np.where(wet, acc[:, 0], 0.0).reshape(z.shape))


@dataclass(frozen=True)
class IrregularSea:
    """A linear irregular sea: Airy components with amplitudes from a JONSWAP spectrum.

    The spectrum S(f) (m²/Hz) is wavespectra's ``construct.frequency.jonswap`` (Hasselmann et
    al. 1973, scaled so that 4√m₀ = Hs) on ``n`` frequencies k Δf spanning 0.5–4 f_p; component i has
    amplitude √(2 S(f_i) Δf), wavenumber from the dispersion relation and a phase drawn from a
    seeded generator (a case is reproducible). The frequencies are multiples of Δf, so the record is
    periodic with period 1/Δf = n T_p/3.5 (171 s for the defaults at T_p = 3 s; longer runs need more
    components).
    """

    hs: float
    tp: float
    gamma: float = 3.3
    depth: float | None = None
    n: int = 200
    seed: int = 1
    g: float = G_ACC

    def __post_init__(self):
        from wavespectra.construct.frequency import jonswap   # optional dependency

        if not self.hs >= 0:
            raise CaseError("sea.wave.height", self.hs, "a significant wave height >= 0 m")
        if not self.tp > 0:
            raise CaseError("sea.wave.period", self.tp, "a peak period > 0 s")
        if not self.gamma >= 1:
            raise CaseError("sea.wave.gamma", self.gamma, "a peak enhancement factor >= 1")
        if int(self.n) < 2:
            raise CaseError("sea.wave.components", self.n, "at least 2 components")
        fp = 1.0 / self.tp
        df = 3.5 * fp / self.n
        f = df * (max(1, round(0.5 * fp / df)) + np.arange(self.n))   # multiples of Δf: periodic in 1/Δf
        S = np.asarray(jonswap(freq=f, fp=fp, gamma=self.gamma, hs=self.hs).values, float)
        amp = np.sqrt(2.0 * S * df)
        omega = 2.0 * np.pi * f
        k = np.array([wavenumber(w, self.depth, self.g) for w in omega])
        # the steepest component must not break on its own (the spectrum's tail is far below)
        steep = 2.0 * amp * k / (2.0 * np.pi)
        if np.any(steep > BREAKING_STEEPNESS):
            raise CaseError("sea.wave.height", self.hs, "an Hs whose spectral components stay below H/L = 1/7")
        phase = np.random.default_rng(self.seed).uniform(0.0, 2.0 * np.pi, self.n)
        for name, val in (("f", f), ("S", S), ("amplitude", amp), ("omega", omega), ("k", k), ("phases", phase)):
            object.__setattr__(self, name, val)
        object.__setattr__(self, "df", df)

    @property
    def m0(self) -> float:
        """Zeroth spectral moment Σ a_i²/2 (m²); 4√m₀ = Hs."""
        return float(np.sum(self.amplitude**2) / 2.0)

    def elevation(self, x, t):
        x = np.asarray(x, float)[..., None]
        return np.sum(self.amplitude * np.cos(self.k * x - self.omega * t + self.phases), axis=-1)

    def kinematics(self, x, z, t):
        """Horizontal u (m/s), u̇ (m/s²): the sum of the components' linear kinematics (wet below η)."""
        x = np.asarray(x, float)
        z = np.asarray(z, float)
        x, z = np.broadcast_arrays(x, z)
        xe, ze = x[..., None], z[..., None]
        th = self.k * xe - self.omega * t + self.phases
        f = _depth_factor(self.k, ze, self.depth)
        u = np.sum(self.amplitude * self.omega * f * np.cos(th), axis=-1)
        ud = np.sum(self.amplitude * self.omega**2 * f * np.sin(th), axis=-1)
        wet = z <= self.elevation(x, t)
        return np.where(wet, u, 0.0), np.where(wet, ud, 0.0)


@dataclass(frozen=True)
class CalmSea:
    """No waves."""

    def elevation(self, x, t):
        return np.zeros_like(np.asarray(x, float))

    def kinematics(self, x, z, t):
        z = np.asarray(z, float)
        return np.zeros_like(z), np.zeros_like(z)


__all__ = ["AiryWave", "StreamWave", "IrregularSea", "CalmSea", "wavenumber", "check_steepness",
           "BREAKING_STEEPNESS"]
