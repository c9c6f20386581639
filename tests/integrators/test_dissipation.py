"""Numerical dissipation of generalized-alpha on an undamped oscillator vs Chung-Hulbert theory.

The test builds the one-step amplification matrix A(Omega = omega h) from the method's defining
equations (balance at n+1-alpha, Newmark update), independently of the implementation, and
measures the per-step decay of the simulated displacement sequence as the largest root of the
3-term linear recurrence it satisfies (Cayley-Hamilton for the 3x3 map).
"""
import numpy as np
import pytest

from drillstring.integrators import GeneralizedAlpha, LinearProblem, integrate


def amplification(solver, Omega):
    am, af, b, g = solver.alpha_m, solver.alpha_f, solver.beta, solver.gamma
    h, w2 = 1.0, Omega ** 2                  # omega h = Omega with h = 1
    A1 = np.array([[(1 - af) * w2, 0.0, 1 - am], [1.0, 0.0, -b * h * h], [0.0, 1.0, -g * h]])
    A0 = np.array([[-af * w2, 0.0, -am], [1.0, h, (0.5 - b) * h * h], [0.0, 1.0, (1 - g) * h]])
    return np.linalg.solve(A1, A0)


def measured_radius(solver, Omega, n=12):
    """Largest |root| of d_{k+3} = c1 d_{k+2} + c2 d_{k+1} + c3 d_k fitted to simulated d_k."""
    problem = LinearProblem(np.array([[1.0]]), np.array([[Omega ** 2]]))
    sol = integrate(solver, problem, 0.0, float(n), [1.0], [0.3], 1.0)
    d = sol.q[:, 0]
    rows = np.array([[d[k + 2], d[k + 1], d[k]] for k in range(n - 2)])
    c = np.linalg.lstsq(rows, d[3:], rcond=None)[0]
    return np.max(np.abs(np.roots([1.0, -c[0], -c[1], -c[2]])))


@pytest.mark.parametrize("rho_inf", [0.3, 0.6, 0.9, 1.0])
def test_high_frequency_limit_is_rho_inf(rho_inf):
    solver = GeneralizedAlpha.chung_hulbert(rho_inf)
    # theory (Chung & Hulbert 1993): spectral radius -> rho_inf as Omega -> infinity. The three
    # roots meet at -rho_inf there (a defective triple root), so at finite Omega they split like
    # Omega^(-2/3): about 7e-5 at 1e6, 3e-6 at 1e8; eigvals of a near-defective matrix are good to
    # ~eps^(1/3) = 6e-6, hence 2e-5 at Omega = 1e8
    assert max(abs(np.linalg.eigvals(amplification(solver, 1e8)))) == pytest.approx(rho_inf, abs=2e-5)
    # simulated at Omega = 1e4 (the triple-root split is 1.5e-3 there, within 3e-3 of rho_inf) and
    # equal to the amplification matrix's radius to the fit's accuracy on a near-triple root
    measured = measured_radius(solver, 1e4)
    assert measured == pytest.approx(rho_inf, abs=3e-3)
    assert measured == pytest.approx(max(abs(np.linalg.eigvals(amplification(solver, 1e4)))),
                                     rel=1e-4)


@pytest.mark.parametrize("make", [lambda: GeneralizedAlpha.chung_hulbert(0.5),
                                  lambda: GeneralizedAlpha.chung_hulbert(0.8),
                                  lambda: GeneralizedAlpha.hht(rho_inf=0.7),
                                  lambda: GeneralizedAlpha.newmark()])
@pytest.mark.parametrize("Omega", [0.3, 1.0, 3.0, 30.0])
def test_decay_per_step_matches_amplification_matrix(make, Omega):
    solver = make()
    theory = max(abs(np.linalg.eigvals(amplification(solver, Omega))))
    assert theory <= 1.0 + 1e-12            # unconditionally stable
    # exact recurrence data; 1e-6 relative is the fit's round-off on 12 samples
    assert measured_radius(solver, Omega) == pytest.approx(theory, rel=1e-6)


def test_newmark_average_acceleration_has_no_dissipation():
    solver = GeneralizedAlpha.newmark()
    for Omega in (0.1, 1.0, 10.0, 1e4):
        assert max(abs(np.linalg.eigvals(amplification(solver, Omega)))) == pytest.approx(1.0, abs=1e-12)


def test_rho_inf_zero_annihilates_high_frequencies():
    # rho_inf = 0: the high-frequency response is removed in two steps (all roots -> 0)
    solver = GeneralizedAlpha.chung_hulbert(0.0)
    problem = LinearProblem(np.array([[1.0]]), np.array([[1e8]]))      # Omega = 1e4 with h = 1
    sol = integrate(solver, problem, 0.0, 4.0, [1.0], [0.0], 1.0)
    assert np.all(np.abs(sol.q[3:, 0]) < 1e-3)   # O(1/Omega) leftovers


def test_parameters_of_special_cases():
    ch1 = GeneralizedAlpha.chung_hulbert(1.0)
    assert (ch1.alpha_m, ch1.alpha_f, ch1.beta, ch1.gamma) == pytest.approx((0.5, 0.5, 0.25, 0.5))
    hht = GeneralizedAlpha.hht(rho_inf=0.5)
    assert (hht.alpha_m, hht.alpha_f) == pytest.approx((0.0, 1.0 / 3.0))
    assert max(abs(np.linalg.eigvals(amplification(hht, 1e8)))) == pytest.approx(0.5, abs=2e-5)
