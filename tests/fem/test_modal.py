"""Natural frequencies against closed forms (validation §4) and Friswell Example 5.9.1 (§5)."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.optimize import brentq

from drillstring.fem.boundary import Supports
from drillstring.fem.geometry import straight_line
from drillstring.fem.modal import campbell, critical_speeds, dof_labels, solve_modes
from drillstring.fem.model import FEModel, PointMass, Sections
from drillstring.fem.section import shear_coefficient

from fem_helpers import E_STEEL, G_STEEL, ID, OD, RHO_STEEL

RPM = 2 * np.pi / 60


def pipe_model(length, n_el, fixed, springs=None, point_masses=(), axial_force=None, euler=False, lumped=False):
    md = np.linspace(0.0, length, n_el + 1)
    xyz, F = straight_line(md)
    sec = Sections.from_pipe(OD, ID, E_STEEL, G_STEEL, RHO_STEEL, n=n_el)
    if euler:   # Euler–Bernoulli limit: no shear flexibility, no rotary inertia
        sec = dataclasses.replace(sec, G=sec.G * 1e9, rho_I=0 * sec.rho_I)
    sup = Supports(fixed=tuple(fixed), springs=springs or {})
    geo = "none" if axial_force is None else "fixed"
    P = None if axial_force is None else np.full(n_el, axial_force)
    return FEModel(xyz, F, sec, sup, point_masses=point_masses, geometric=geo, axial_force=P, lumped=lumped)


def modes_of(model, k, **kw):
    kinds, vi, wi = dof_labels(model)
    return solve_modes(model.linear_stiffness(model.axial_force), model.mass(), k,
                       dof_kind=kinds, v_idx=vi, w_idx=wi, **kw)


def axial_freqs(n_el, L=3000.0, lumped=False):
    nn = n_el + 1
    # fixed top: all DOFs at node 0; lateral and torsion held everywhere so only axial modes remain
    fixed = [0] + [6 * i + k for i in range(nn) for k in (1, 2, 3, 4, 5)]
    m = modes_of(pipe_model(L, n_el, fixed, lumped=lumped), 3)
    return m.frequency_hz


def test_axial_fixed_free_closed_form_and_rate():
    c = np.sqrt(E_STEEL / RHO_STEEL)
    exact = np.array([(2 * n - 1) * c / (4 * 3000.0) for n in (1, 2, 3)])
    assert exact == pytest.approx([0.4279, 1.2838, 2.1396], abs=1e-4)   # README values, 4 digits
    f = axial_freqs(300)
    # linear bar elements with consistent mass: relative error ≈ (k h)²/24 ≈ 1e-5 here
    assert f == pytest.approx(exact, rel=5e-5)
    errs = [abs(axial_freqs(n)[2] - exact[2]) / exact[2] for n in (20, 40, 80)]
    slopes = np.diff(np.log(errs)) / np.log(0.5)
    assert slopes == pytest.approx([2.0, 2.0], abs=0.1)   # second order in h
    # consistent mass bounds the frequencies from above, lumped mass from below (both O(h²))
    assert np.all(axial_freqs(40) > exact) and np.all(axial_freqs(40, lumped=True) < exact)


def test_torsion_with_end_inertia():
    L, Ib = 3000.0, 600.0
    J = np.pi * (OD**4 - ID**4) / 32
    ct = np.sqrt(G_STEEL / RHO_STEEL)
    x = brentq(lambda x: x * np.tan(x) - RHO_STEEL * J * L / Ib, 1e-9, np.pi / 2 - 1e-9)
    f_exact = x * ct / L / (2 * np.pi)
    assert f_exact == pytest.approx(0.10691, abs=1e-5)
    n_el = 200
    nn = n_el + 1
    fixed = [3] + [6 * i + k for i in range(nn) for k in (0, 1, 2, 4, 5)]
    m = modes_of(pipe_model(L, n_el, fixed, point_masses=[PointMass(n_el, 0.0, 0.0, Ib)]), 2)
    # fundamental is nearly a rigid-inertia mode: mesh error ~ (x h/L)²/24 ≈ 1e-7
    assert m.frequency_hz[0] == pytest.approx(f_exact, rel=1e-5)
    assert m.kind[0] == "torsional"


def lateral_freqs(n_el, T, euler=True, L=30.0):
    nn = n_el + 1
    # pinned–pinned in both planes; axial and torsion held so only bending remains
    fixed = [1, 2, 6 * n_el + 1, 6 * n_el + 2] + [6 * i + k for i in range(nn) for k in (0, 3)]
    m = modes_of(pipe_model(L, n_el, fixed, axial_force=T, euler=euler), 6)
    assert np.all(m.kind == "lateral")
    return m.frequency_hz[::2]          # the two planes give equal pairs


@pytest.mark.parametrize("T,expected", [(0.0, [0.3744, 1.4977, 3.3698]), (200e3, [1.4899, 3.2499, 5.4839])])
def test_tensioned_pinned_span(T, expected):
    EI = E_STEEL * np.pi * (OD**4 - ID**4) / 64
    mlin = RHO_STEEL * np.pi * (OD**2 - ID**2) / 4
    n = np.arange(1, 4)
    k = n * np.pi / 30.0
    exact = np.sqrt(k**4 * EI / mlin + k**2 * T / mlin) / (2 * np.pi)
    assert exact == pytest.approx(expected, abs=1e-4)     # README, 4 decimals
    f = lateral_freqs(40, T)
    # cubic elements: bending error O(h⁴) ~1e-7; K_G consistent, O(h²) ~1e-4 at T = 200 kN
    assert f == pytest.approx(exact, rel=3e-4)
    if T == 0.0:
        # Timoshenko element against the exact Timoshenko pinned–pinned frequencies: the
        # lower root of (ρAω² − κGAk²)(ρIω² − EIk² − κGA) = (κGAk)²
        nu = E_STEEL / (2 * G_STEEL) - 1
        kap = float(shear_coefficient(OD, ID, nu))
        A = np.pi * (OD**2 - ID**2) / 4
        I = EI / E_STEEL
        kGA = kap * G_STEEL * A
        a = RHO_STEEL * A * RHO_STEEL * I
        b = -(RHO_STEEL * A * (EI * k**2 + kGA) + RHO_STEEL * I * kGA * k**2)
        c = kGA * k**2 * (EI * k**2 + kGA) - (kGA * k) ** 2
        w2 = (-b - np.sqrt(b**2 - 4 * a * c)) / (2 * a)
        f_timo = np.sqrt(w2) / (2 * np.pi)
        # shear and rotary inertia lower the third mode by 5e-4 relative (not negligible)
        assert 1 - f_timo[2] / exact[2] == pytest.approx(5.05e-4, rel=0.02)
        errs = [abs(lateral_freqs(n, T, euler=False)[2] / f_timo[2] - 1) for n in (20, 40, 160)]
        # the FE converges onto the exact Timoshenko value from above (consistent mass), 4th order
        # while Φ = 12EI/(κGAh²) is small and slower once the elements get short (Φ ≈ 10 at
        # h = 0.19 m); 160 elements are within 2e-7 (measured 1.3e-7)
        assert errs[0] > errs[1] > errs[2] and errs[2] < 2e-7


def test_lateral_convergence_rates():
    EI = E_STEEL * np.pi * (OD**4 - ID**4) / 64
    mlin = RHO_STEEL * np.pi * (OD**2 - ID**2) / 4
    k = 3 * np.pi / 30.0
    f0 = np.sqrt(k**4 * EI / mlin) / (2 * np.pi)
    e0 = [abs(lateral_freqs(n, 0.0)[2] - f0) / f0 for n in (4, 8, 16)]
    s0 = np.diff(np.log(e0)) / np.log(0.5)
    assert s0 == pytest.approx([4.0, 4.0], abs=0.25)     # Hermite cubics: 4th order in h
    T = 200e3
    fT = np.sqrt(k**4 * EI / mlin + k**2 * T / mlin) / (2 * np.pi)
    eT = [abs(lateral_freqs(n, T)[2] - fT) / fT for n in (8, 16, 32)]
    sT = np.diff(np.log(eT)) / np.log(0.5)
    assert np.all(sT > 1.8)   # geometric stiffness term converges at least at second order


def friswell_rotor(n_el=6, fixed=()):
    """Friswell et al. Example 5.9.1: a 1.5 m shaft on two bearings (1 MN/m) with two disks at a
    third and two thirds of its length, in ``n_el`` elements; ``fixed``: DOFs held."""
    E, G, rho = 211e9, 81.2e9, 7810.0
    xyz, F = straight_line(np.linspace(0.0, 1.5, n_el + 1))
    sec = Sections.from_pipe(0.05, 0.0, E, G, rho, n=n_el)

    def disk(node, D, d=0.05, w=0.07):
        m = rho * np.pi * w * (D**2 - d**2) / 4
        Ip = m * (D**2 + d**2) / 8
        return PointMass(node, m, Ip / 2 + m * w**2 / 12, Ip)

    springs = {6 * i + k: 1e6 for i in (0, n_el) for k in (1, 2)}
    return FEModel(xyz, F, sec, Supports(fixed=fixed, springs=springs),
                   point_masses=[disk(n_el // 3, 0.28), disk(2 * n_el // 3, 0.35)], geometric="none")


@pytest.mark.parametrize("rpm,expected", [
    (0.0, [86.66, 86.66, 274.31, 274.31, 650.41, 716.78]),
    (4000.0, [85.39, 87.80, 251.78, 294.71, 600.18, 650.41]),
])
def test_friswell_example_5_9_1(rpm, expected):
    m = friswell_rotor()
    kinds, vi, wi = dof_labels(m)
    # min_omega drops the free axial/torsional rigid-body modes
    r = solve_modes(m.linear_stiffness(), m.mass(), 10, G=m.gyroscopic_matrix(), spin=rpm * RPM,
                    dof_kind=kinds, v_idx=vi, w_idx=wi, min_omega=1.0)
    assert r.omega[:6] == pytest.approx(expected, rel=1e-3)   # the book's tolerance, README §5
    if rpm:
        # backward/forward pairs; the forward branch stiffens with spin (gyroscopic)
        assert list(r.whirl[:4]) == ["backward", "forward", "backward", "forward"]
        assert r.whirl[5] == "planar" and r.kind[5] == "torsional"


def test_campbell_and_critical_speed_of_friswell_rotor():
    m = friswell_rotor()
    kinds, vi, wi = dof_labels(m)
    spins = np.linspace(0.0, 4000.0, 41) * RPM
    cd = campbell(m.linear_stiffness(), m.mass(), m.gyroscopic_matrix(), spins, 8,
                  dof_kind=kinds, v_idx=vi, w_idx=wi, min_omega=1.0)
    crit = critical_speeds(cd, orders=(1.0,))
    # first 1× crossings: backward then forward branch of the first mode, both below 90 rad/s
    assert crit[0]["whirl"] == "backward" and crit[1]["whirl"] == "forward"
    for c in crit[:2]:
        # at the crossing the mode's frequency equals the spin: check by re-solving there
        r = solve_modes(m.linear_stiffness(), m.mass(), 10, G=m.gyroscopic_matrix(), spin=c["spin"],
                        dof_kind=kinds, v_idx=vi, w_idx=wi, min_omega=1.0)
        om = r.omega
        # linear interpolation over 100 rpm steps of a smooth branch: error well below 0.1 %
        assert np.min(np.abs(om - c["spin"])) / c["spin"] < 1e-3


def test_sparse_gyroscopic_path_matches_dense_and_the_book(monkeypatch):
    import drillstring.fem.modal as modal
    # axial and torsion held at node 0: K is then regular for the shift-invert at σ = 0
    m = friswell_rotor(72, fixed=(0, 3))
    kinds, vi, wi = dof_labels(m)
    args = (m.linear_stiffness(), m.mass(), 8)
    kw = dict(G=m.gyroscopic_matrix(), spin=4000 * RPM, dof_kind=kinds, v_idx=vi, w_idx=wi, min_omega=1.0)
    assert m.n > modal.DENSE_LIMIT
    sparse = solve_modes(*args, **kw)
    monkeypatch.setattr(modal, "DENSE_LIMIT", 10**6)
    dense = solve_modes(*args, **kw)
    # shift-invert Arnoldi against QZ on the scaled pencil: both accurate to ~1e-11 here (the
    # unscaled pencil lost 6 digits, ‖K‖/‖M‖ ~ 1e12; that is why the dense path scales it)
    assert sparse.omega == pytest.approx(dense.omega, rel=1e-9)
    assert list(sparse.whirl) == list(dense.whirl)
    lat = sparse.omega[sparse.kind == "lateral"][:5]
    # 72 elements converge onto Friswell's 6-element values within 2e-4 (book tolerance 1e-3)
    assert lat == pytest.approx([85.39, 87.80, 251.78, 294.71, 600.18], rel=1e-3)


def test_compression_past_euler_load_reports_divergence_modes():
    EI = E_STEEL * np.pi * (OD**4 - ID**4) / 64
    pe = np.pi**2 * EI / 30.0**2          # 13.6 kN, pinned–pinned 30 m
    nn = 41
    fixed = [1, 2, 6 * 40 + 1, 6 * 40 + 2] + [6 * i + k for i in range(nn) for k in (0, 3)]
    below = modes_of(pipe_model(30.0, 40, fixed, axial_force=-0.5 * pe), 4)
    assert below.unstable == 0
    # Euler–Bernoulli with the tension term: ω₁² ∝ (1 − P/P_e), so half the Euler load lowers f₁ by √½
    assert below.frequency_hz[0] == pytest.approx(0.3744 * np.sqrt(0.5), rel=2e-3)
    past = modes_of(pipe_model(30.0, 40, fixed, axial_force=-2.2 * pe), 4)
    assert past.unstable == 2             # the first buckling mode in each plane (the 2nd needs 4 P_e)
