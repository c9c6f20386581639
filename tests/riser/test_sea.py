"""The sea against closed forms: dispersion, Airy kinematics and decay, Morison, wind, spectra."""
import numpy as np
import pytest

from drillstring.errors import CaseError
from drillstring.sea import AiryWave, Current, IrregularSea, StreamWave, morison, morison_peak, wavenumber
from drillstring.sea.environment import sea_from_spec
from drillstring.sea.loads import current_drag, wind_force_per_length
from drillstring.sea.spec import SeaSpec

G = 9.80665


@pytest.mark.parametrize("T,h", [(3.0, 285.0), (3.0, 1.0), (10.0, 20.0), (15.0, 5.0), (8.0, 3000.0)])
def test_dispersion_solved_to_1e_10(T, h):
    w = 2 * np.pi / T
    k = wavenumber(w, h, G)
    # the relation itself, relative to ω²: the issue asks for 1e-10
    assert abs(G * k * np.tanh(k * h) - w**2) / w**2 < 1e-10


def test_dispersion_limits():
    w = 2 * np.pi / 3.0
    # deep water (kh ≈ 128): tanh kh = 1 to machine precision, k = ω²/g
    assert wavenumber(w, 285.0, G) == pytest.approx(w**2 / G, rel=1e-14)
    assert 2 * np.pi / wavenumber(w, None, G) == pytest.approx(G * 3.0**2 / (2 * np.pi), rel=1e-14)
    # shallow water: k h → ω h/√(gh) (1 + (kh)²/6 + …); at kh ≈ 0.03 the next term is 1.5e-4
    h = 0.1
    k = wavenumber(2 * np.pi / 30.0, h, G)
    k0 = (2 * np.pi / 30.0) / np.sqrt(G * h)
    assert k == pytest.approx(k0 * (1 + (k0 * h) ** 2 / 6), rel=1e-6)   # O((kh)^4) ≈ 1e-7 left


def test_airy_velocity_and_decay_against_the_formula():
    H, T, h = 1.0, 8.0, 30.0
    wave = AiryWave(H, T, h, g=G)
    k, om = wave.k, 2 * np.pi / T
    z = np.linspace(-h, 0.0, 13)
    for t, x in ((0.0, 0.0), (1.3, 4.0), (5.1, -7.0)):
        u, ud = wave.kinematics(np.full_like(z, x), z, t)
        th = k * x - om * t
        wet = z <= H / 2 * np.cos(th)
        f = np.cosh(k * (z + h)) / np.sinh(k * h)      # written out (no overflow at kh ≈ 2.3)
        np.testing.assert_allclose(u, np.where(wet, np.pi * H / T * f * np.cos(th), 0), rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(ud, np.where(wet, 2 * np.pi**2 * H / T**2 * f * np.sin(th), 0), rtol=1e-12,
                                   atol=1e-14)
    # deep water: the orbital velocity decays as e^{kz}; at half a wavelength down, e^{-π}
    deep = AiryWave(0.8, 3.0, 285.0, g=G)
    u0, _ = deep.kinematics(0.0, 0.0, 0.0)
    uL, _ = deep.kinematics(0.0, -deep.length / 2, 0.0)
    assert u0 == pytest.approx(np.pi * 0.8 / 3.0, rel=1e-12)
    assert uL / u0 == pytest.approx(np.exp(-np.pi), rel=1e-12)
    assert deep.length == pytest.approx(14.047, abs=1e-3)    # gT²/2π, the paper's "3 m" is not this


def test_breaking_and_dispersion_errors():
    with pytest.raises(CaseError, match="1/7"):
        AiryWave(3.0, 3.0, 285.0)         # H/L = 3/14.05 = 0.21 > 1/7
    AiryWave(2.0, 3.0, 285.0)             # 0.142 < 1/7: accepted
    # the paper's 3 m wavelength at 3 s contradicts the dispersion relation: refused, value given
    spec = SeaSpec.model_validate({"water_depth": "285 m", "wave": {"model": "airy", "height": "0.8 m",
                                                                    "period": "3 s", "length": "3 m"}})
    with pytest.raises(CaseError, match=r"14\.047"):
        sea_from_spec(spec, G)


def test_morison_steady_current_on_a_fixed_cylinder():
    rho, D, cd, U = 1025.0, 0.53, 1.2, 1.5
    f, J = morison(np.array([U, 0.0]), np.zeros(2), np.zeros(2), D, rho, cd, 1.0, v_reg=0.0)
    assert f[0] == pytest.approx(0.5 * rho * cd * D * U**2, rel=1e-14) and f[1] == 0.0
    assert current_drag(U, D, rho, cd) == pytest.approx(f[0], rel=1e-14)      # seed 003 eq. 4
    # relative velocity: a cylinder moving with the current feels nothing; against it, (2U)²
    assert morison(np.array([U, 0.0]), np.zeros(2), np.array([U, 0.0]), D, rho, cd, 1.0, 0.0)[0][0] == 0.0
    assert morison(np.array([U, 0.0]), np.zeros(2), np.array([-U, 0.0]), D, rho, cd, 1.0, 0.0)[0][0] == \
        pytest.approx(4 * f[0], rel=1e-14)
    # Jacobian ∂f/∂ẋ against central differences (step 1e-6 m/s: truncation ~1e-12 relative)
    u, xd = np.array([0.7, -0.4]), np.array([0.1, 0.3])
    _, J = morison(u, np.zeros(2), xd, D, rho, cd, 1.0, v_reg=1e-4)
    num = np.zeros((2, 2))
    for j in range(2):
        e = np.zeros(2)
        e[j] = 1e-6
        num[:, j] = (morison(u, np.zeros(2), xd + e, D, rho, cd, 1.0, 1e-4)[0]
                     - morison(u, np.zeros(2), xd - e, D, rho, cd, 1.0, 1e-4)[0]) / 2e-6
    np.testing.assert_allclose(J, num, rtol=1e-7)


def test_morison_inertia_in_a_wave_amplitude_and_phase():
    rho, D, cm = 1025.0, 0.53, 2.0
    wave = AiryWave(0.8, 3.0, 285.0, g=G)
    z = -2.0
    t = np.linspace(0.0, 3.0, 601)
    u, ud = wave.kinematics(np.zeros_like(t), np.full_like(t, z), t)
    uv = np.stack([u, np.zeros_like(u)], axis=1)
    udv = np.stack([ud, np.zeros_like(ud)], axis=1)
    f, _ = morison(uv, udv, np.zeros_like(uv), D, rho, 0.0, cm - 1.0)      # C_d = 0: inertia only
    amp = rho * cm * np.pi * D**2 / 4 * 2 * np.pi**2 * 0.8 / 3.0**2 * np.exp(wave.k * z)
    np.testing.assert_allclose(f[:, 0], amp * np.sin(-2 * np.pi * t / 3.0), rtol=1e-10, atol=1e-9)
    # the inertia force leads the velocity by a quarter period (90°)
    t_u, t_f = t[np.argmax(u)], t[np.argmax(f[:, 0])]
    assert ((t_u - t_f) % 3.0) == pytest.approx(0.75, abs=t[1])


def test_morison_peak_is_the_cycle_maximum():
    th = np.linspace(0, 2 * np.pi, 200001)
    for u0, ud0 in ((0.84, 1.75), (1.5, 0.1), (0.2, 3.0)):
        peak = morison_peak(u0, ud0, 0.53, 1025.0, 1.2, 2.0)
        ad = 0.5 * 1025.0 * 1.2 * 0.53 * u0**2
        ai = 0.25 * 1025.0 * np.pi * 0.53**2 * 2.0 * ud0
        brute = np.max(ad * np.cos(th) * np.abs(np.cos(th)) + ai * np.sin(th))
        assert peak == pytest.approx(brute, rel=1e-8)     # grid of 2e5 points: error ~(Δθ)² ≈ 1e-9


def test_wind_is_seed_003_eq_1():
    # F1 = K1 K2 α v² A_s with K1 0.5, K2 1, α 0.613: 1 m/s on 15 m of a 0.53 m riser
    assert wind_force_per_length(1.0, 0.53) * 15.0 == pytest.approx(0.5 * 1.0 * 0.613 * 1.0 * 0.53 * 15.0)


def test_current_profiles():
    c = Current(1.5, 0.2, "linear", 300.0)
    np.testing.assert_allclose(c.speed(np.array([0.0, -150.0, -300.0, 5.0])), [1.5, 0.85, 0.2, 0.0])
    p = Current(1.5, 0.0, "power", 300.0)
    assert p.speed(-150.0) == pytest.approx(1.5 * 0.5 ** (1 / 7))
    with pytest.raises(CaseError):
        Current(1.0, 0.0, "log", 300.0)


def test_jonswap_sea_has_its_significant_height():
    sea = IrregularSea(2.0, 8.0, gamma=3.3, depth=500.0, n=300, seed=3)
    # 4√m0 = Hs: wavespectra scales S to Hs; bins cover 0.5–4 f_p, the tails outside hold < 0.5 %
    assert 4 * np.sqrt(sea.m0) == pytest.approx(2.0, rel=5e-3)
    assert sea.f[np.argmax(sea.S)] == pytest.approx(1 / 8.0, abs=sea.df)
    # the record's variance over its period 1/Δf is m0 (the components are orthogonal there)
    t = np.linspace(0, 1 / sea.df, 4001)[:-1]
    eta = np.sum(sea.amplitude * np.cos(-sea.omega * t[:, None] + sea.phases), axis=1)   # x = 0, all t at once
    assert eta[17] == pytest.approx(float(sea.elevation(0.0, t[17])), rel=1e-12)
    assert np.var(eta) == pytest.approx(sea.m0, rel=1e-6)


def test_stream_function_wave_tends_to_airy_at_low_steepness():
    # H/L = 0.0036: the second-order terms are O(ka) ≈ 1 % of the first at most; measured 1e-4
    s = StreamWave(0.05, 3.0, 285.0, order=5, g=G)
    a = AiryWave(0.05, 3.0, 285.0, g=G)
    z = np.array([-0.5, -1.0, -3.0])
    np.testing.assert_allclose(s.kinematics(0.0, z, 0.0)[0], a.kinematics(0.0, z, 0.0)[0], rtol=2e-3)
    assert s.length == pytest.approx(a.length, rel=1e-3)    # amplitude dispersion (ka)² ≈ 1e-4
