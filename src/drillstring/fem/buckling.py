"""Linearized buckling about a static state: the uniform extra compression that makes the tangent singular.

About an equilibrium the lateral stiffness is K_t = K₀ + P K_G + K_contact (K_contact holds the
wall's radial stiffness and the circumferential stiffness F_n/ρ of a pipe lying in a round
hole: the normal force turns with the contact point). An added uniform compression F lowers
it by F·K_G¹ (K_G per newton of tension), so the onset is the smallest F with
det(K_t − F K_G¹) = 0, found as the largest eigenvalue 1/F of K_G¹ φ = (1/F) K_t φ. For a pipe
on the low side of a straight inclined hole this is Dawson & Paslay's sinusoidal load
2√(EI w sin α / r) when the pipe is long against the buckle half-wave π(EI r/(w sin α))^¼.
In a vertical hole (no contact before onset) the onset depends on where the string is held:
bit pinned and the top held 8.36 (EI/w)^(1/3) above it gives Lubinski's 1.94 (EI w²)^(1/3), the
top held at the hook of a 500–3000 m string 1.65–1.45, no lateral reaction at the bit 1.019
(``tests/fem/test_buckling_bc.py``, docs/TND.md).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

from ..errors import ConvergenceError
from .model import FEModel
from .static import StaticState


def contact_springs(model: FEModel, q_full):
    """Node blocks (nn,6,6) of the frictionless contact tangent at a state (−∂f_n/∂q)."""
    if model.contact is None:
        return None
    _, Bq, _, _ = model.contact_force(q_full, np.zeros_like(q_full), friction=False)
    return -Bq


def buckling_load(model: FEModel, state: StaticState, n: int = 1):
    """Smallest ``n`` extra uniform compressions (N) that buckle the string about ``state``, and modes."""
    P = model.axial_forces(state.q_full) if model.geometric != "none" else None
    Kt = model.linear_stiffness(P, contact_springs(model, state.q_full)).tocsc()
    Kt = 0.5 * (Kt + Kt.T)
    KG1 = model.asm.csr(model.asm.data(model.KGn)).tocsc()
    # ARPACK on K_G¹ φ = μ K_t φ (K_t SPD about a stable state), μ = 1/F largest
    lu = spla.splu(Kt)
    op = spla.LinearOperator(Kt.shape, matvec=lambda x: lu.solve(KG1 @ x))
    try:
        v0 = np.random.default_rng(0).standard_normal(Kt.shape[0])    # reproducible runs
        mu, phi = spla.eigs(op, k=n + 2, which="LR", tol=1e-10, v0=v0)
    except spla.ArpackNoConvergence as exc:
        raise ConvergenceError(f"buckling eigen-solve did not converge ({exc})") from exc
    mu = mu.real
    keep = mu > 0
    order = np.argsort(-mu[keep])[:n]
    return 1.0 / mu[keep][order], phi[:, keep][:, order].real
