"""Top-drive speed control shared by the models: a PI law with a smooth torque limit.

    τ = sat(τ₀ + k_p (Ω_sp − ω) + k_i (Φ_sp − φ)),   sat(x) = x / (1 + |x/τ_max|⁸)^(1/8),

with Φ_sp the integral of the set point, so the integral of the speed error is the angle lag
and the controller needs no state of its own. sat is within 0.02 % of x at half the limit and
smooth everywhere (Newton-friendly); there is no anti-windup. Used by the FE transient's top
drive (:mod:`drillstring.transient.topdrive`) and the torsional model's
(:mod:`drillstring.torsion.topdrive`).
"""
from __future__ import annotations

import math

from numba import njit

__all__ = ["saturate", "pi_torque"]

_P = 8.0


@njit(cache=True)
def saturate(x: float, limit: float) -> tuple[float, float]:
    """sat(x) and its derivative for a torque limit ``limit`` (N·m; inf: no limit)."""
    if not math.isfinite(limit):
        return x, 1.0
    y = abs(x / limit) ** _P
    return x / (1.0 + y) ** (1.0 / _P), (1.0 + y) ** (-(1.0 + 1.0 / _P))


@njit(cache=True)
def pi_torque(omega_sp: float, phi_sp: float, omega: float, phi: float, kp: float, ki: float,
              limit: float = math.inf, bias: float = 0.0) -> tuple[float, float, float]:
    """Motor torque (N·m) and its derivatives with respect to φ and ω (see the module docstring)."""
    tau, ds = saturate(bias + kp * (omega_sp - omega) + ki * (phi_sp - phi), limit)
    return tau, -ki * ds, -kp * ds
