"""Distributed and nodal loads: gravity with buoyancy, mass unbalance, fluid drag, added mass.

Gravity (seed 000 eq. 5, any inclination): the buoyed weight per length w (N/m) acts along
+TVD; in an element's chord frame its components (q_x, q_y, q_z) give the consistent nodal
loads of a uniform load on a cubic beam: q L/2 at each end and end moments ±q L²/12 (signs
from θz = dv/dx, θy = −dw/dx). With a mud of density ρ_f the weight is m g (1 − ρ_f/ρ_s)
(Archimedes for a string open to the mud inside and out); gas drilling has ρ_f ≈ 0.

Unbalance (seed 000 eq. 6): a mass eccentricity e at phase φ = θx + β rotates with the spin
angle, so the centrifugal force m e θ̇x² (cos φ, sin φ) in the node's (h, r) plane follows the
string however far it has turned. The θ̈x part (m e θ̈x (sin φ, −cos φ)) is left out: it
vanishes at constant speed and would make the mass matrix depend on the state.

Fluid (seed 001 Table 1): added mass C_a ρ_f π D²/4 per length on lateral motion, and drag
½ ρ_f C_d D |V| V per length opposing lateral velocity V (C_a = 1.7, C_d = 1 in seed 001).
"""
from __future__ import annotations

import numpy as np
from numba import njit

G_ACC = 9.80665


def buoyancy_factor(rho_steel, mud_density):
    """1 − ρ_f/ρ_s, the ratio of buoyed to air weight."""
    return 1.0 - np.asarray(mud_density, float) / np.asarray(rho_steel, float)


def gravity_element_loads(elem_frames, L, weight):
    """Consistent nodal loads (ne,12) in chord frames of a buoyed weight ``weight`` (N/m) along +TVD."""
    R = np.asarray(elem_frames, float)
    q = R[:, :, 2] * np.asarray(weight, float)[:, None]   # chord components of w·(0,0,1)
    qx, qy, qz = q[:, 0], q[:, 1], q[:, 2]
    f = np.zeros((R.shape[0], 12))
    f[:, 0] = f[:, 6] = qx * L / 2
    f[:, 1] = f[:, 7] = qy * L / 2
    f[:, 2] = f[:, 8] = qz * L / 2
    f[:, 5] = qy * L**2 / 12
    f[:, 11] = -qy * L**2 / 12
    f[:, 4] = -qz * L**2 / 12
    f[:, 10] = qz * L**2 / 12
    return f


def added_mass_per_length(od, fluid_density, Ca):
    """Lateral added mass C_a ρ_f π D²/4 (kg/m)."""
    return Ca * fluid_density * np.pi * np.asarray(od, float) ** 2 / 4.0


@njit(cache=True)
def unbalance_kernel(theta, omega, me, beta):
    """Centrifugal unbalance forces at nodes.

    theta, omega: (n,) spin angle θx (rad) and speed θ̇x (rad/s); me: (n,) m·e (kg·m);
    beta: (n,) phase (rad). Returns f (n,2) on (v, w), df/dθx (n,2), df/dθ̇x (n,2).
    """
    n = theta.shape[0]
    f = np.zeros((n, 2))
    dth = np.zeros((n, 2))
    dom = np.zeros((n, 2))
    for i in range(n):
        c = np.cos(theta[i] + beta[i])
        s = np.sin(theta[i] + beta[i])
        w2 = omega[i] * omega[i]
        f[i, 0] = me[i] * w2 * c
        f[i, 1] = me[i] * w2 * s
        dth[i, 0] = -me[i] * w2 * s
        dth[i, 1] = me[i] * w2 * c
        dom[i, 0] = 2.0 * me[i] * omega[i] * c
        dom[i, 1] = 2.0 * me[i] * omega[i] * s
    return f, dth, dom


@njit(cache=True)
def drag_kernel(V, coef, v_reg):
    """Quadratic fluid drag on lateral velocity V (n,2): f = −coef |V| V, coef = ½ρ C_d D L (kg/m).

    |V| is regularized as √(V² + v_reg²) so the Jacobian stays finite at rest.
    Returns f (n,2) and df/dV (n,2,2).
    """
    n = V.shape[0]
    f = np.zeros((n, 2))
    J = np.zeros((n, 2, 2))
    for i in range(n):
        a = V[i, 0]
        b = V[i, 1]
        s = np.sqrt(a * a + b * b + v_reg * v_reg)
        f[i, 0] = -coef[i] * s * a
        f[i, 1] = -coef[i] * s * b
        J[i, 0, 0] = -coef[i] * (s + a * a / s)
        J[i, 0, 1] = -coef[i] * a * b / s
        J[i, 1, 0] = J[i, 0, 1]
        J[i, 1, 1] = -coef[i] * (s + b * b / s)
    return f, J
