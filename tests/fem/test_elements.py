"""Each element matrix on its own, against mechanics it must reproduce exactly."""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.fem import elements as el
from drillstring.fem.section import area, second_moment, shear_coefficient

L, E, G = 2.0, 207e9, 79.3e9
OD, ID = 0.127, 0.10861
A, I = float(area(OD, ID)), float(second_moment(OD, ID))
J = 2 * I
KAP = float(shear_coefficient(OD, ID, E / (2 * G) - 1))


def rigid_modes(L):
    """Rigid-body motions of a 12-DOF element on the x axis (columns)."""
    R = np.zeros((12, 6))
    for k in range(3):                       # translations
        R[k, k] = R[6 + k, k] = 1.0
    R[3, 3] = R[9, 3] = 1.0                  # rotation about x
    R[4, 4] = R[10, 4] = 1.0; R[8, 4] = -L   # rotation about y: w = −θy x
    R[5, 5] = R[11, 5] = 1.0; R[7, 5] = L    # rotation about z: v = θz x
    return R


def test_stiffness_symmetric_and_annihilates_rigid_motion():
    K = el.stiffness([L], E, G, A, I, J, KAP)[0]
    assert np.allclose(K, K.T, rtol=0, atol=1e-6 * np.abs(K).max())
    # rigid motion stores no strain energy: residual forces at round-off level of K
    assert np.abs(K @ rigid_modes(L)).max() < 1e-9 * np.abs(K).max()
    assert np.linalg.matrix_rank(K, tol=1e-9 * np.abs(K).max()) == 6


def test_cantilever_tip_deflection_is_exact_timoshenko():
    # one element is exact for a tip load: δ = PL³/(3EI) + PL/(κGA), in both planes
    K = el.stiffness([L], E, G, A, I, J, KAP)[0]
    free = np.arange(6, 12)
    for dof in (7, 8):
        f = np.zeros(6); f[dof - 6] = 1000.0
        d = np.linalg.solve(K[np.ix_(free, free)], f)
        exact = 1000.0 * L**3 / (3 * E * I) + 1000.0 * L / (KAP * G * A)
        assert d[dof - 6] == pytest.approx(exact, rel=1e-12)
    # tip rotation sign convention: θz = +dv/dx, θy = −dw/dx
    f = np.zeros(6); f[1] = 1.0; d = np.linalg.solve(K[np.ix_(free, free)], f)
    assert d[5] > 0
    f = np.zeros(6); f[2] = 1.0; d = np.linalg.solve(K[np.ix_(free, free)], f)
    assert d[4] < 0


def test_axial_and_torsion_blocks():
    K = el.stiffness([L], E, G, A, I, J, KAP)[0]
    assert K[0, 0] == pytest.approx(E * A / L) and K[0, 6] == pytest.approx(-E * A / L)
    assert K[3, 3] == pytest.approx(G * J / L) and K[3, 9] == pytest.approx(-G * J / L)


def test_euler_limit():
    K = el.stiffness([L], E, G * 1e12, A, I, J, KAP)[0]
    c = E * I / L**3
    assert K[1, 1] == pytest.approx(12 * c, rel=1e-9)
    assert K[5, 5] == pytest.approx(4 * c * L**2, rel=1e-9)
    assert K[5, 11] == pytest.approx(2 * c * L**2, rel=1e-9)


@pytest.mark.parametrize("lumped", [False, True])
def test_mass_matrix_rigid_body_inertia(lumped):
    m, rI, rJ = 30.0, 0.02, 0.04
    phi = el.shear_parameter(L, E, G, A, I, KAP)
    M = el.mass([L], m, m, rI, rJ, phi, lumped=lumped)[0]
    R = rigid_modes(L)
    Mr = R.T @ M @ R
    # translation: total mass m L; spin: ρJ L; tilt about y/z: m L³/3 + ρI L (about node a)
    for k in range(3):
        assert Mr[k, k] == pytest.approx(m * L, rel=1e-12)
    assert Mr[3, 3] == pytest.approx(rJ * L, rel=1e-12)
    if not lumped:
        for k in (4, 5):
            assert Mr[k, k] == pytest.approx(m * L**3 / 3 + rI * L, rel=1e-12)
    assert np.allclose(M, M.T)
    assert np.all(np.linalg.eigvalsh(M) > 0)


def test_geometric_stiffness_energy_of_rigid_tilt():
    # a rigid tilt θ of a bar under tension P lifts its load by P L θ²/2: θᵀ K_G θ = L θ²
    KG = el.geometric_stiffness([L])[0]
    R = rigid_modes(L)
    for k in (4, 5):
        assert R[:, k] @ KG @ R[:, k] == pytest.approx(L, rel=1e-12)
    assert np.abs(KG @ R[:, :4]).max() < 1e-12


def test_gyroscopic_skew_and_rigid_tilt_moment():
    phi = el.shear_parameter(L, E, G, A, I, KAP)
    rJ = 0.05
    Gm = el.gyroscopic([L], rJ, phi)[0]
    assert np.allclose(Gm, -Gm.T)
    R = rigid_modes(L)
    # a rigid tilt rate θ̇z about z under spin Ω about x gives the moment M_y = ρJ L Ω θ̇z
    # (dH/dt of the angular momentum ρJ L Ω along the tilting axis (1, θz, −θy))
    assert R[:, 4] @ Gm @ R[:, 5] == pytest.approx(rJ * L, rel=1e-12)
    assert R[:, 5] @ Gm @ R[:, 4] == pytest.approx(-rJ * L, rel=1e-12)


def test_shear_coefficient_solid_limit():
    nu = 0.3
    assert shear_coefficient(0.05, 0.0, nu) == pytest.approx(6 * (1 + nu) / (7 + 6 * nu))
    # thin tube limit (m → 1): κ → 2(1+ν)/(4+3ν) (Cowper)
    assert shear_coefficient(1.0, 0.99999, nu) == pytest.approx(2 * (1 + nu) / (4 + 3 * nu), rel=1e-4)
