"""The riser on the string's beam element against tensioned-beam closed forms, and its input checks."""
import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import j0, y0

from drillstring.errors import CaseError
from drillstring.fem.section import area, second_moment
from drillstring.riser.analysis import (bending_stress, build_case_riser, riser_static, riser_transient)
from drillstring.riser.loads import MorisonLoad, PaperLoad, paper_amplitude, paper_amplitudes, static_current_loads
from drillstring.riser.model import build_riser, plane_modes
from drillstring.riser.spec import RiserSpec
from drillstring.sea.environment import sea_from_spec
from drillstring.sea.spec import SeaSpec, parse_table

G = 9.80665
OD, ID, L = 0.53, 0.48, 300.0


def _sea(depth=L, **kw):
    spec = SeaSpec.model_validate({"water_depth": depth, **kw})
    return spec, sea_from_spec(spec, G)


def _pinned(**kw):
    base = dict(length=L, od=OD, id=ID, top_joint="free", bottom_joint="free", element_length=5.0,
                damping_ratio=0.0)
    base.update(kw)
    return RiserSpec(**base)


def test_natural_frequencies_uniform_tension_closed_form():
    # no gravity: the tension is T0 all along; a pinned-pinned tensioned Euler beam has
    # ω_n² = [(nπ/L)⁴ EI + (nπ/L)² T] / m, m the lateral mass (steel + added mass, all submerged)
    T = 5.0e5
    spec, sea = _sea()
    r = build_riser(_pinned(top_tension=T), sea, g=0.0)
    st = riser_static(r, spec)
    np.testing.assert_allclose(r.model.axial_forces(st.q_full), T, rtol=1e-10)
    w, _, _ = plane_modes(r, st.q_full, 5)
    EI = 210e9 * second_moment(OD, ID)
    m = 7850 * area(OD, ID) + 1.0 * 1025 * np.pi * OD**2 / 4
    n = np.arange(1, 6)
    exact = np.sqrt(((n * np.pi / L) ** 4 * EI + (n * np.pi / L) ** 2 * T) / m)
    # The element is Timoshenko with rotary inertia, the closed form Euler–Bernoulli: shear
    # flexibility and rotary inertia lower the FE frequencies by an amount growing like n² that
    # no mesh refinement removes (measured -1.5e-6 at n = 1 to -1.5e-4 at n = 5, the same to
    # 3e-6 with 10, 5 and 2.5 m elements; a 13x stiffer shear modulus cuts it 3x). So: below
    # the closed form, by less than 2e-4 over the first five modes.
    assert np.all(w < exact)
    np.testing.assert_allclose(w, exact, rtol=2e-4)


def _bessel_frequencies(m, w_eff, T_bottom, T_top, n):
    """Roots ω of J0(a_b)Y0(a_t) − J0(a_t)Y0(a_b), a = 2ω√(m T)/w: a taut string whose tension
    grows linearly with height (T = T_b + w s), fixed at both ends."""
    def det(om):
        ab, at = 2 * om * np.sqrt(m * T_bottom) / w_eff, 2 * om * np.sqrt(m * T_top) / w_eff
        return j0(ab) * y0(at) - j0(at) * y0(ab)
    grid = np.linspace(1e-3, 4.0, 40001)
    d = det(grid)
    roots = [brentq(det, grid[i], grid[i + 1]) for i in np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]]
    return np.array(roots[:n])


def test_natural_frequencies_weight_varying_tension_bessel_solution():
    # the riser's own effective weight makes T fall linearly to the wellhead; with the bending
    # stiffness made negligible (E / 1e4: (π/L)² EI/T ≈ 1e-7) the riser is the hanging-chain
    # problem m ÿ = (T(s) y')', solved by J0 and Y0
    spec, sea = _sea()
    r = build_riser(_pinned(E=210e9 / 1e4, top_tension=3.0e5), sea, g=G)    # T: 300 kN at the top, 49 kN at the bottom
    st = riser_static(r, spec)
    w_eff = float(r.effective_weight[0])
    assert np.allclose(r.effective_weight, w_eff)           # all submerged: uniform
    m = float(r.model.sec.m_lateral[0])
    w, _, _ = plane_modes(r, st.q_full, 6)
    exact = _bessel_frequencies(m, w_eff, r.bottom_tension, r.top_tension, 6)
    # FE (60 elements) above the exact roots by a discretization error that grows with n and is
    # largest where the tension, hence the local wavelength, is smallest (the wellhead):
    # measured 2.2e-4 at n = 1 to 8.3e-4 at n = 6 (5e-6 to 4e-5 at 900 kN top tension)
    np.testing.assert_allclose(w, exact, rtol=1.5e-3)
    assert np.all(w > exact)
    # and the uniform-tension answer at the mean tension is 9 % off: the test tells them apart
    Tm = 0.5 * (r.top_tension + r.bottom_tension)
    uniform = np.arange(1, 7) * np.pi / L * np.sqrt(Tm / m)
    assert np.min(np.abs(uniform / exact - 1)) > 0.05


def test_static_deflection_under_uniform_current_closed_form():
    # EI y'''' − T y'' = q, y = y'' = 0 at both ends:
    # y = q/(Tλ²)[cosh λ(x − L/2)/cosh(λL/2) − 1] + q x (L − x)/(2T), λ² = T/EI
    T, U = 5.0e5, 1.0
    spec, sea = _sea(current={"surface": f"{U} m/s"}, morison={"cd": 1.0, "cm": 2.0})
    r = build_riser(_pinned(top_tension=T), sea, g=0.0)
    st = riser_static(r, spec)
    q = 0.5 * 1025 * 1.0 * OD * U**2
    EI = 210e9 * second_moment(OD, ID)
    lam = np.sqrt(T / EI)
    x = r.md
    y = q / (T * lam**2) * (np.cosh(lam * (x - L / 2)) / np.cosh(lam * L / 2) - 1) + q * x * (L - x) / (2 * T)
    fe = st.q_full.reshape(-1, 6)[:, 1]
    # the bending stiffness matters (λL = 13): 4.7 % below the taut string's q L²/(8T)
    assert y.max() < 0.96 * q * L**2 / (8 * T)
    # loads lumped on tributary lengths: an O(h²) error, measured 7.7e-4, 1.9e-4, 4.8e-5 of the
    # peak with 10, 5, 2.5 m elements (second order); 5 m here
    np.testing.assert_allclose(fe, y, atol=3e-4 * y.max())
    # the dynamic load at rest in a calm sea is the same as the static one
    f, _ = MorisonLoad(r, spec).node_forces(0.0, np.zeros(r.n_nodes * 6))
    loads = static_current_loads(r, spec)
    np.testing.assert_allclose(f[:, 0], [loads.get(6 * k + 1, 0.0) for k in range(r.n_nodes)], rtol=1e-12)


def test_negative_tension_and_water_depth_errors():
    spec, sea = _sea(depth=285.0)
    with pytest.raises(CaseError, match="riser.top_tension"):
        build_riser(_pinned(top_tension=1.0e5), sea, g=G)       # less than the effective weight
    with pytest.raises(CaseError, match="riser.top_tension"):
        parse_table(RiserSpec, {"od": "530 mm", "id": "480 mm", "length": "300 m", "top_tension": "-1 kN"}, "riser")
    _, deep = _sea(depth=400.0)
    with pytest.raises(CaseError, match="sea.water_depth"):
        build_riser(_pinned(top_tension=1e6), deep, g=G)


def test_effective_weight_and_tension_profile():
    spec, sea = _sea(depth=285.0)
    r = build_riser(_pinned(top_tension_factor=1.0, mud_density=1025.0), sea, g=G)
    As, Ai, Ao = area(OD, ID), np.pi * ID**2 / 4, np.pi * OD**2 / 4
    dry = (7850 * As + 1025 * Ai) * G
    wet = dry - 1025 * Ao * G
    assert r.top_tension == pytest.approx(7850 * As * G * L)          # seed 003: T ≈ the riser weight
    assert r.bottom_tension == pytest.approx(r.top_tension - dry * 15.0 - wet * 285.0, rel=1e-12)
    st = riser_static(r, spec)
    np.testing.assert_allclose(r.model.axial_forces(st.q_full), r.tension(), rtol=1e-9)


def test_paper_amplitude_is_eqs_1_to_4():
    spec, sea = _sea(depth=285.0, loads="paper", wave={"model": "airy", "height": "0.8 m", "period": "3 s"},
                     current={"surface": "1.5 m/s"}, wind={"speed": "1 m/s"})
    r = build_riser(_pinned(top_tension_factor=1.0), sea, g=G)
    A = paper_amplitude(r, spec)
    dry = r.z > 0
    np.testing.assert_allclose(A[dry], 0.5 * 1.0 * 0.613 * 1.0**2 * OD)           # eqs. 1–2
    deep = r.z < -40.0                                                               # waves decayed (e^{-18})
    np.testing.assert_allclose(A[deep], 0.5 * OD * 1.2 * 1025 * 1.5**2, rtol=1e-7)   # eq. 4
    # at the surface the wave adds its eq.-3 peak: inertia-dominated (a_i ≥ 2 a_d) there
    ai = 0.25 * 1025 * np.pi * OD**2 * 2.0 * (2 * np.pi**2 * 0.8 / 9.0)
    surf = np.argmin(np.abs(r.z))
    assert A[surf] == pytest.approx(0.5 * OD * 1.2 * 1025 * 1.5**2 + ai, rel=1e-9)
    # the paper's 3 m "wavelength" as the decay length instead: only the top metres change
    A3 = paper_amplitude(r, spec, decay_length=3.0)
    assert np.sum(A3 * (r.wet_length + r.dry_length)) < np.sum(A * (r.wet_length + r.dry_length))
    # eq. 5's A: the wind on exactly the 15 m in air, the water's load on the 285 m below
    load = PaperLoad(r, spec)
    assert r.dry_length.sum() == pytest.approx(15.0) and r.wet_length.sum() == pytest.approx(285.0)
    air, water = paper_amplitudes(r, spec)
    assert np.sum(air * r.dry_length) == pytest.approx(0.5 * 0.613 * 1.0**2 * OD * 15.0, rel=1e-12)
    assert load.total == pytest.approx(np.sum(air * r.dry_length + water * r.wet_length), rel=1e-12)


def test_transient_starts_in_equilibrium_and_follows_the_vessel():
    # calm sea with current: from the static state the riser must stay there (loads consistent)
    spec = SeaSpec.model_validate({"water_depth": "285 m", "current": {"surface": "1.0 m/s"}})
    rs = RiserSpec(length=L, od=OD, id=ID, top_tension_factor=1.0, element_length=10.0, duration=1.0,
                   time_step=0.1)
    r = build_case_riser(rs, spec, 0.0, G)
    res = riser_transient(r, spec)
    drift = np.max(np.abs(res.displacement - res.static_displacement[None]))
    assert drift < 1e-6 * np.max(np.abs(res.static_displacement))
    # a vessel surge of 2 m: the top follows exactly (prescribed), the riser below less
    rs2 = rs.model_copy(update={"vessel": rs.vessel.model_copy(update={"surge_amplitude": 2.0, "surge_period": 8.0}),
                                "duration": 2.0})
    r2 = build_case_riser(rs2, spec, 0.0, G)
    res2 = riser_transient(r2, spec)
    np.testing.assert_allclose(res2.displacement[:, 0, 0] - res2.static_displacement[0, 0],
                               2.0 * np.sin(2 * np.pi * res2.t / 8.0), atol=1e-12)
    assert np.all(np.isfinite(bending_stress(r2, np.zeros(r2.n_nodes * 6))))
