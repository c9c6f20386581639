"""Environmental loads per unit length of a vertical cylinder: current, wind, Morison.

All forces are per metre of cylinder (N/m) in the horizontal plane, as 2-vectors (north,
east) where a direction matters.

* Current (seed 003 eq. 4 is its drag, ½ d C_d ρ v²): a profile U(z) over the water column,
  ``uniform``, ``linear`` from the surface to the seabed speed, or the ``power`` law
  U_s ((z + h)/h)^{1/7} (DNV-RP-C205 §4.1.4 for tidal current).
* Wind above the water line (seed 003 eqs. 1–2): F₁ = K₁K₂ α v² A_s with α = 0.613 N·s²/m⁴;
  since α = ½ρ_air (ρ_air = 1.226 kg/m³) this is drag with C_d = K₁K₂, and per metre of a
  cylinder of diameter D it is K₁K₂ α v² D. The physical mode uses the relative velocity,
  K₁K₂ α D |v − ẋ|(v − ẋ).
* Morison (seed 003 eq. 3, with the relative velocity of a moving cylinder):
  f = ½ ρ C_d D |u − ẋ|(u − ẋ) + ρ C_m A u̇ − ρ C_a A ẍ, C_m = 1 + C_a, A = πD²/4. The last term
  is the added mass: the riser model puts it into its mass matrix, so :func:`morison` returns
  the first two and their Jacobian with respect to ẋ.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import CaseError

#: Wind pressure coefficient α of seed 003 eq. 2 (N·s²/m⁴) = ½ρ_air.
WIND_ALPHA = 0.613


@dataclass(frozen=True)
class Current:
    """Current profile over a water column of depth h (m); speeds in m/s along ``direction``."""

    surface: float = 0.0
    seabed: float = 0.0
    profile: str = "uniform"
    depth: float = 1.0
    exponent: float = 1.0 / 7.0

    def __post_init__(self):
        if self.profile not in ("uniform", "linear", "power"):
            raise CaseError("sea.current.profile", self.profile, "one of 'uniform', 'linear', 'power'")
        if not self.depth > 0:
            raise CaseError("sea.water_depth", self.depth, "a depth > 0 m")

    def speed(self, z):
        """U(z) (m/s) at elevation z (m, 0 at the surface, −h at the seabed); zero above water."""
        z = np.asarray(z, float)
        s = np.clip((z + self.depth) / self.depth, 0.0, 1.0)     # 0 at the seabed, 1 at the surface
        if self.profile == "uniform":
            u = np.full_like(s, self.surface)
        elif self.profile == "linear":
            u = self.seabed + (self.surface - self.seabed) * s
        else:
            u = self.surface * s ** self.exponent
        return np.where(z <= 0.0, u, 0.0)


def current_drag(speed, diameter, rho, cd):
    """Seed 003 eq. 4: f_t = ½ d C_d ρ v |v| (N/m) on a fixed cylinder."""
    v = np.asarray(speed, float)
    return 0.5 * diameter * cd * rho * v * np.abs(v)


def wind_force_per_length(speed, diameter, k1=0.5, k2=1.0, alpha=WIND_ALPHA):
    """Seed 003 eqs. 1–2 per metre of a cylinder: K₁K₂ α v |v| D (N/m); K₁ 0.5, K₂ 1 as in the paper."""
    v = np.asarray(speed, float)
    return k1 * k2 * alpha * v * np.abs(v) * diameter


def morison(u, udot, xdot, diameter, rho, cd, ca, v_reg=1e-6):
    """Morison force per metre on a moving vertical cylinder, added mass excluded.

    u, udot: fluid velocity (m/s) and acceleration (m/s²); xdot: cylinder velocity (m/s);
    arrays (..., 2) in the horizontal plane. Returns f (..., 2) (N/m) and ∂f/∂ẋ (..., 2, 2)
    (N·s/m²). |u − ẋ| is regularized as √(|u − ẋ|² + v_reg²) so the Jacobian is finite at
    zero relative velocity.
    """
    u = np.asarray(u, float)
    ur = u - np.asarray(xdot, float)
    s = np.sqrt(np.sum(ur * ur, axis=-1) + v_reg**2)
    cdrag = 0.5 * rho * cd * diameter
    f = cdrag * s[..., None] * ur + rho * (1.0 + ca) * np.pi * diameter**2 / 4.0 * np.asarray(udot, float)
    eye = np.eye(2)
    sd = np.where(s > 0.0, s, 1.0)[..., None, None]     # s = 0 only with v_reg = 0 and ur = 0: then ur ur/s = 0
    J = -cdrag * (s[..., None, None] * eye + ur[..., :, None] * ur[..., None, :] / sd)
    return f, J


def morison_peak(u0, udot0, diameter, rho, cd, cm):
    """Largest value over a wave cycle of eq. 3 with u = u₀ cos θ, u̇ = u̇₀ sin θ (N/m).

    F(θ) = a_d cos θ|cos θ| + a_i sin θ, a_d = ½ρ C_d D u₀², a_i = ¼ρπD² C_m u̇₀; its maximum is
    a_i when a_i ≥ 2 a_d (inertia dominated) and a_d + a_i²/(4 a_d) otherwise (set dF/dθ = 0:
    sin θ = a_i/(2 a_d)).
    """
    ad = 0.5 * rho * cd * diameter * np.asarray(u0, float) ** 2
    ai = 0.25 * rho * np.pi * diameter**2 * cm * np.asarray(udot0, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        mixed = ad + ai**2 / np.where(ad > 0, 4.0 * ad, 1.0)
    return np.where(ai >= 2.0 * ad, ai, mixed)


__all__ = ["Current", "current_drag", "wind_force_per_length", "morison", "morison_peak", "WIND_ALPHA"]
