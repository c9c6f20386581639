"""Top boundary motions and the top-drive model (seed 000 eqs. 9–10).

:func:`ramp_motion` — a DOF moved at a speed ramped linearly from ``v0`` to ``v1`` over ``T``
(value, rate, acceleration), used for an imposed spin of the top and an imposed hook motion.

:class:`PITopDrive` — an ``extra_terms`` object on the top node's spin: a motor of inertia J
(a point inertia on node 0, added by the builder) driven by a PI speed controller,

    τ = sat(τ₀ + k_p (Ω_sp(t) − θ̇₀) + k_i (Φ_sp(t) − θ₀)),   Φ_sp = ∫ Ω_sp dt,

the integral of the speed error written in closed form as the angle lag, so the controller
adds no state (the law and its smooth torque limit: :mod:`drillstring.controls`). τ₀ is the
static surface torque, so a run that starts in steady rotation starts in balance.
"""
from __future__ import annotations

import numpy as np

from ..controls import pi_torque
from .bitrock import LAW_PI_TOP_DRIVE, LazySparse


def ramp_motion(v0: float, v1: float, T: float, x0: float = 0.0):
    """motion(t) → (x, ẋ, ẍ) of a speed ramped linearly from v0 to v1 over T (s), then held."""
    v0, v1, T, x0 = float(v0), float(v1), float(T), float(x0)

    def motion(t: float):
        if T > 0.0 and t < T:
            a = (v1 - v0) / T
            return x0 + v0 * t + 0.5 * a * t * t, v0 + a * t, a
        xT = x0 + 0.5 * (v0 + v1) * T
        return xT + v1 * (t - T), v1, 0.0

    return motion


class PITopDrive:
    """PI speed-controlled top drive acting on the spin of node 0 (module docstring)."""

    def __init__(self, n_nodes, omega0, omega1, ramp_time, kp, ki, torque_limit, tau0=0.0):
        self.nf = 6 * n_nodes
        self.i = 3
        self.kp, self.ki, self.limit, self.tau0 = float(kp), float(ki), float(torque_limit), float(tau0)
        self.setpoint = ramp_motion(omega0, omega1, ramp_time)
        self.last = 0.0

    def torque(self, t, theta, omega):
        phi_sp, om_sp, _ = self.setpoint(t)
        return pi_torque(om_sp, phi_sp, omega, theta, self.kp, self.ki, self.limit, self.tau0)

    def compiled_law(self, t):
        """(kind, (θx of the top, −1), parameters of :func:`~drillstring.controls.pi_torque` at t)."""
        phi_sp, om_sp, _ = self.setpoint(t)
        return LAW_PI_TOP_DRIVE, (self.i, -1), (om_sp, phi_sp, self.kp, self.ki, self.limit, self.tau0)

    def force_entries(self, t, q_full, v_full):
        """((θx of the top,), (τ,)): the force of :meth:`evaluate` without its Jacobians."""
        tau = self.torque(t, q_full[self.i], v_full[self.i])[0]
        self.last = tau
        return (self.i,), (tau,)

    def evaluate(self, t, q_full, v_full):
        tau, dth, dom = self.torque(t, q_full[self.i], v_full[self.i])
        self.last = tau
        f = np.zeros(self.nf)
        f[self.i] = tau
        K = LazySparse([self.i], [self.i], [dth], self.nf)
        C = LazySparse([self.i], [self.i], [dom], self.nf)
        return f, K, C

    def commit(self, t, q_full, v_full):
        pass

    def state_dict(self):
        return {}

    def load_state(self, d):
        pass


__all__ = ["ramp_motion", "PITopDrive"]
