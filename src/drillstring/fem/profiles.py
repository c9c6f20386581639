"""Section forces and stresses along the string from a state (pure functions of model and q).

Element end forces s = K₀ d − f_eq in the chord frame (d = T q + d_geom − d_free) give the
section resultants: axial force N (tension > 0), torque (positive as the surface torque that
turns the string clockwise), the bending-moment vector and shear;
the equivalent (von Mises) stress at the outer fibre combines σ = N/A + M·OD/(2I) with
τ = T·OD/(2J) (transverse shear stress is left out: it peaks on the neutral axis, where the
bending stress vanishes, and is two orders smaller in slender pipe).
"""
from __future__ import annotations

import numpy as np

from .model import FEModel


def section_forces(model: FEModel, q_full, scale=1.0):
    """Dict of element resultants (ne,): axial_force, torque, bending_moment, and end values.

    ``bending_moment`` is the element's mean moment EI(θ_b − θ_a)/L (the mean curvature times EI,
    what a constant hole curvature sets); the end values include the span's own loading.
    """
    s = model.element_end_forces(q_full, scale)
    Na, Nb = -s[:, 0], s[:, 6]
    # torque in the drilling sense: positive where the string above turns the string below
    # clockwise (as the surface torque), i.e. θx decreasing down-hole
    Ta, Tb = s[:, 3], -s[:, 9]
    Ma, Mb = -s[:, 4:6], s[:, 10:12]
    d = model.element_deformation(q_full, scale)
    EI_L = model.sec.E * model.sec.I / model.L
    Mm = EI_L[:, None] * (d[:, 10:12] - d[:, 4:6])
    return {
        "axial_force": 0.5 * (Na + Nb),
        "torque": 0.5 * (Ta + Tb),
        "bending_moment": np.linalg.norm(Mm, axis=1),
        "bending_moment_ends": np.stack([np.linalg.norm(Ma, axis=1), np.linalg.norm(Mb, axis=1)], 1),
        "axial_force_ends": np.stack([Na, Nb], 1),
        "torque_ends": np.stack([Ta, Tb], 1),
    }


def stresses(model: FEModel, forces):
    """Bending and von Mises stress (Pa) per element, the larger of the two element ends."""
    sec = model.sec
    c = sec.od / 2
    sb = forces["bending_moment_ends"] * (c / sec.I)[:, None]
    sa = forces["axial_force_ends"] / sec.A[:, None]
    tau = forces["torque_ends"] * (c / sec.J)[:, None]
    vm = np.sqrt((np.abs(sa) + sb) ** 2 + 3 * tau**2)
    return {"bending_stress": sb.max(axis=1), "von_mises": vm.max(axis=1)}
