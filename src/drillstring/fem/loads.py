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
def unbalance_node(theta, omega, me, beta):
    """Centrifugal unbalance force at one node.

    theta, omega: spin angle θx (rad) and speed θ̇x (rad/s); me: m·e (kg·m); beta: phase (rad).
    Returns (f_v, f_w, ∂f_v/∂θx, ∂f_w/∂θx, ∂f_v/∂θ̇x, ∂f_w/∂θ̇x).
    """
    c = np.cos(theta + beta)
    s = np.sin(theta + beta)
    w2 = omega * omega
    return (me * w2 * c, me * w2 * s, -me * w2 * s, me * w2 * c,
            2.0 * me * omega * c, 2.0 * me * omega * s)


@njit(cache=True)
def drag_node(a, b, coef, v_reg):
    """Quadratic fluid drag on the lateral velocity (a, b) of one node: f = −coef |V| V.

    coef = ½ρ C_d D L (kg/m); |V| is regularized as √(V² + v_reg²) so the Jacobian stays
    finite at rest. Returns (f_v, f_w, ∂f_v/∂v̇, ∂f_v/∂ẇ = ∂f_w/∂v̇, ∂f_w/∂ẇ).
    """
    s = np.sqrt(a * a + b * b + v_reg * v_reg)
    return (-coef * s * a, -coef * s * b, -coef * (s + a * a / s), -coef * a * b / s,
            -coef * (s + b * b / s))
