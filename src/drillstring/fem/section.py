"""Cross-section properties of hollow circular pipe (SI).

All functions are vectorized over arrays of sections.
"""
from __future__ import annotations

import numpy as np


def area(od, id_):
    """Cross-section area A = π (OD² − ID²)/4 (m²)."""
    od = np.asarray(od, float)
    id_ = np.asarray(id_, float)
    return np.pi * (od**2 - id_**2) / 4.0


def second_moment(od, id_):
    """Area moment of inertia about a diameter I = π (OD⁴ − ID⁴)/64 (m⁴)."""
    od = np.asarray(od, float)
    id_ = np.asarray(id_, float)
    return np.pi * (od**4 - id_**4) / 64.0


def polar_moment(od, id_):
    """Polar moment J = 2 I (m⁴), the torsion constant of a circular tube."""
    return 2.0 * second_moment(od, id_)


def shear_coefficient(od, id_, nu):
    """Timoshenko shear coefficient κ of a hollow circle (Cowper 1966).

    κ = 6(1+ν)(1+m²)² / [(7+6ν)(1+m²)² + (20+12ν) m²], m = ID/OD; for a solid section
    (m = 0) this is 6(1+ν)/(7+6ν), the value Friswell et al. (2010) use.
    """
    od = np.asarray(od, float)
    m = np.asarray(id_, float) / od
    nu = np.asarray(nu, float)
    a = (1.0 + m**2) ** 2
    return 6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m**2)


def poisson(E, G):
    """Poisson's ratio ν = E/(2G) − 1 of an isotropic material."""
    return np.asarray(E, float) / (2.0 * np.asarray(G, float)) - 1.0
