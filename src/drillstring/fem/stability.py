"""Stability of a static state past buckling, and the mesh a buckled string needs.

**Which measure.** The static state q* is stable when small disturbances of the transient
model M q̈ + C q̇ + r(q) = 0 about it do not grow: when the tangent J = ∂r/∂q at q* has no
real negative eigenvalue ω² of J φ = ω² M φ. The model's J is not symmetric: the
stress-stiffening force P K_G d uses the axial force P = a·q of the chord (not the stretch
of the bent element), so J holds the lateral rows' ∂(P K_G d)/∂q_axial = (K_G d) aᵀ but not
their transpose, and the friction adds μ ∂N/∂q to the axial rows. For a straight element
(lateral w, axial Δ) J is block triangular, [[k, 0], [k K_G w, K_lat + P K_G]], so its
eigenvalues are those of its diagonal blocks: those of the symmetric linearization
K_lin = K₀ + Σ P K_G + frictionless contact springs (the modal analysis's matrix). The
energy-consistent Hessian of a stretching beam, [[k, k gᵀ], [k g, K_lat + P K_G + k g gᵀ]]
(g = K_G w), has the Schur complement K_lat + P K_G on the lateral DOFs too (the axial chain
of a string held at the top and loaded at the bit is statically determinate), so it has
K_lin's inertia. The symmetric part ½(J + Jᵀ) does not: its Schur complement is
K_lat + P K_G − ¼ k g gᵀ, indefinite wherever the pipe is bent. Measured on the 600 m test
well sliding at 55 kN (``tests/fem/test_static_sliding.py``, 15 m elements): K_lin has 8
negative eigenvalues (−35.5 … −4.3 s⁻²); the frictionless and the frictional J have the same 8
real negative eigenvalues to 3 digits (dense QZ, no complex ones with a negative real part), and
½(J + Jᵀ) has 14–15 negative pivots. So the count used is K_lin's, exact by Sylvester's law
(:func:`~drillstring.fem.modal.negative_eigenvalues`, one banded factorization).

**The mesh.** Wall contact acts at the nodes only. An element whose two nodes lie on the wall
is a span held at both ends; under a compression beyond its own Euler load it has no stable
shape in the model (the real pipe would touch the wall in between). For the cubic element
with the consistent K_G that load is 12 EI/L² (the exact pinned span: π² EI/L²; the
element's end rotations θ_a = −θ_b give (4 − 2) EI/L = P (4 + 1) L/30). The 600 m test well
sliding at 55 kN (drill pipe EI = 5.6e5 N·m²) has no stable state with 15 m or 12 m drill-pipe
elements (max −P L²/EI = 20.5 and 13.3: 8 and 11 negative eigenvalues at every equilibrium
found) and stable ones with 10, 7.5 and 5 m (9.3, 5.3, 2.4: none). :func:`span_load_ratio`
gives −P L²/(12 EI) per element (> 1: no stable state on that mesh) and
:func:`element_length_limit` the longest element for a compression with a margin.
"""
from __future__ import annotations

import numpy as np

from .model import FEModel

SPAN_EULER = 12.0   # the one-element Euler load of a span held at both nodes, in EI/L² (docstring)


def linearized_stiffness(model: FEModel, q_full):
    """K_lin = K₀ + Σ P K_G + frictionless contact springs about ``q_full`` (reduced CSR)."""
    from .buckling import contact_springs   # fem.buckling imports fem.static, which imports this module

    return model.linear_stiffness(model.axial_forces(q_full), contact_springs(model, q_full))


def unstable_modes(model: FEModel, q_full) -> int:
    """Negative eigenvalues of K_lin at ``q_full`` (the measure of the module docstring; 0 for a
    string in tension everywhere, −1 when the count is not decidable: a zero pivot)."""
    from .modal import negative_eigenvalues

    if model.contact is None or not np.any(model.axial_forces(q_full) < 0):
        return 0
    return negative_eigenvalues(linearized_stiffness(model, q_full).tocsc())


def span_load_ratio(model: FEModel, q_full) -> np.ndarray:
    """−P L² / (12 EI) per element (ne,): compression over the Euler load of the element's span
    held at both nodes (> 1: no stable state with the pipe on the wall at both nodes)."""
    P = model.axial_forces(q_full)
    return -P * model.L**2 / (SPAN_EULER * model.sec.E * model.sec.I)


def element_length_limit(EI, compression, margin: float = 2.0):
    """Longest element (m) whose span Euler load 12 EI/L² is ``margin`` × the ``compression`` (N > 0)."""
    return np.sqrt(SPAN_EULER * np.asarray(EI, float) / (margin * np.maximum(np.asarray(compression, float), 1e-300)))


def overlong_elements(model: FEModel, q_full):
    """(MD of the top and bottom of the elements with span_load_ratio > 1, the longest stable
    element length there with a margin of 2) or None when there is none."""
    ratio = span_load_ratio(model, q_full)
    bad = np.flatnonzero(ratio > 1.0)
    if not bad.size:
        return None
    P = model.axial_forces(q_full)[bad]
    EI = (model.sec.E * model.sec.I)[bad]
    return (float(model.node_md[bad[0]]), float(model.node_md[bad[-1] + 1]),
            float(np.min(element_length_limit(EI, -P))))
