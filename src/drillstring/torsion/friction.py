"""Soft-string Coulomb friction torque along the string, regularized for implicit integration.

Static capacity per metre (validation README section 6, Aarsnes & Shor 2018):

    tau_s(x) = mu g sin(alpha(x)) rho A r_o      (N*m/m)

with rho the *steel* density and A the steel cross-section: the formula as published, no buoyancy,
no tool joints (the published Well B numbers, tau_m ~ 19.5 kN*m, follow from it).

Torque opposing a node's rotation at speed omega (rad/s), for a nodal capacity T_s (N*m):

    tau(omega) = T_s * tanh(omega / omega_reg) * [f_rat + (1 - f_rat) h(|omega|)]

- tanh(omega / omega_reg) regularizes sign(omega): below omega_reg << omega_c the pipe "sticks"
  (it creeps at a speed ~omega_reg while the torque it carries stays below T_s);
- h = 1 (static level) below omega_c - width and 0 (kinetic level f_rat T_s) above omega_c, with a
  C1 cubic step in between ("threshold", the stick threshold omega_c of Aarsnes & Shor, whose model
  switches to the kinetic level at omega_c); or "stribeck": h = exp(-(|omega| / omega_c)^2).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from drillstring.errors import CaseError


@dataclass(frozen=True)
class SoftStringFriction:
    """Friction parameters.

    mu: static friction coefficient (-); f_rat: kinetic / static ratio in (0, 1]; omega_c: stick
    threshold speed (rad/s); width: speed range below omega_c over which the level falls from static
    to kinetic (rad/s, default 0.1 omega_c); omega_reg: regularization speed of sign(omega) (rad/s,
    default 0.01 omega_c); shape: "threshold" or "stribeck".
    """

    mu: float = 0.3
    f_rat: float = 0.65
    omega_c: float = 1.5
    width: float | None = None
    omega_reg: float | None = None
    shape: Literal["threshold", "stribeck"] = "threshold"

    def __post_init__(self):
        if not (self.mu >= 0.0 and np.isfinite(self.mu)):
            raise CaseError("friction.mu", self.mu, "a finite friction coefficient >= 0")
        if not (0.0 < self.f_rat <= 1.0):
            raise CaseError("friction.f_rat", self.f_rat, "a kinetic/static ratio in (0, 1]")
        if not (self.omega_c > 0.0 and np.isfinite(self.omega_c)):
            raise CaseError("friction.omega_c", self.omega_c, "a threshold speed > 0 rad/s")
        if self.shape not in ("threshold", "stribeck"):
            raise CaseError("friction.shape", self.shape, "'threshold' or 'stribeck'")
        if not (0.0 < self.transition_width <= self.omega_c):
            raise CaseError("friction.width", self.width, f"a speed in (0, omega_c = {self.omega_c}] rad/s")
        if not (0.0 < self.regularization < self.omega_c):
            raise CaseError("friction.omega_reg", self.omega_reg,
                            f"a speed in (0, omega_c = {self.omega_c}) rad/s")

    @property
    def transition_width(self) -> float:
        return 0.1 * self.omega_c if self.width is None else float(self.width)

    @property
    def regularization(self) -> float:
        return 0.01 * self.omega_c if self.omega_reg is None else float(self.omega_reg)


def static_capacity_per_metre(mu: float, inclination, rho, area, r_outer, g: float = 9.80665):
    """mu g sin(alpha) rho A r_o (N*m/m), elementwise."""
    return mu * g * np.sin(np.asarray(inclination, float)) * np.asarray(rho, float) \
        * np.asarray(area, float) * np.asarray(r_outer, float)


def friction_torque(omega: np.ndarray, capacity: np.ndarray, law: SoftStringFriction):
    """Friction torque opposing rotation and its derivative d tau / d omega (vectorized).

    omega: node speeds (rad/s); capacity: static capacities T_s (N*m). Returns (tau, dtau).
    """
    w = np.abs(omega)
    reg = np.tanh(omega / law.regularization)
    dreg = (1.0 - reg * reg) / law.regularization
    if law.shape == "threshold":
        d = law.transition_width
        s = np.clip((w - (law.omega_c - d)) / d, 0.0, 1.0)
        h = 1.0 - s * s * (3.0 - 2.0 * s)
        dh = -6.0 * s * (1.0 - s) / d
    else:
        h = np.exp(-(w / law.omega_c) ** 2)
        dh = -2.0 * w / law.omega_c ** 2 * h
    level = law.f_rat + (1.0 - law.f_rat) * h
    tau = capacity * reg * level
    # d|omega|/d omega = sign(omega); reg * sign(omega) = |reg|
    dtau = capacity * (dreg * level + np.abs(reg) * (1.0 - law.f_rat) * dh)
    return tau, dtau
