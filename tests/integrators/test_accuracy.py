"""Order of accuracy: slope of max error vs step on linear and nonlinear oscillators."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from drillstring.integrators import CentralDifference, GeneralizedAlpha, LinearProblem, integrate

M_, K_, C_ = 1.0, (2.0 * np.pi) ** 2, 0.3          # 1 Hz oscillator, light damping
T_END = 2.0
STEPS = (100, 200, 400, 800)
# the Duffing term (k3 q^3 = 1.5 k q at q = 1) needs finer steps to reach the asymptotic range
STEPS_NL = (400, 800, 1600, 3200)


def _slopes(errors):
    return np.diff(np.log(errors)) / np.log(0.5)


class Duffing:
    """m a + c v + k q + k3 q^3 = F sin(3 t): nonlinear stiffness, analytic tangents."""

    n_dof = 1
    k3 = 60.0

    def mass(self):
        return np.array([[M_]])

    def force(self, t, q, v):
        return np.array([C_ * v[0] + K_ * q[0] + self.k3 * q[0] ** 3 - np.sin(3.0 * t)])

    def tangent_stiffness(self, t, q, v):
        return np.array([[K_ + 3.0 * self.k3 * q[0] ** 2]])

    def tangent_damping(self, t, q, v):
        return np.array([[C_]])


def _reference(k3):
    rhs = lambda t, y: [y[1], (np.sin(3 * t) - C_ * y[1] - K_ * y[0] - k3 * y[0] ** 3) / M_]
    return solve_ivp(rhs, (0, T_END), [1.0, 0.0], method="DOP853", rtol=1e-13, atol=1e-14,
                     dense_output=True).sol


SOLVERS = {
    "newmark": GeneralizedAlpha.newmark(),
    "hht_0.1": GeneralizedAlpha.hht(0.1),
    "ch_0.8": GeneralizedAlpha.chung_hulbert(0.8),
    "ch_0.5": GeneralizedAlpha.chung_hulbert(0.5),
    "ch_0": GeneralizedAlpha.chung_hulbert(0.0),
}


@pytest.mark.parametrize("name", list(SOLVERS))
@pytest.mark.parametrize("nonlinear", [False, True])
def test_second_order(name, nonlinear):
    solver = SOLVERS[name]
    if nonlinear:
        problem, ref = Duffing(), _reference(Duffing.k3)
    else:
        problem = LinearProblem(np.array([[M_]]), np.array([[K_]]), np.array([[C_]]),
                                lambda t: np.array([np.sin(3.0 * t)]))
        ref = _reference(0.0)
    errors = []
    for n in (STEPS_NL if nonlinear else STEPS):
        sol = integrate(solver, problem, 0.0, T_END, [1.0], [0.0], T_END / n)
        errors.append(np.max(np.abs(sol.q[:, 0] - ref(sol.t)[0])))
    slopes = _slopes(errors)
    # asymptotic slope 2; the finest pair of steps is in the asymptotic range (measured slopes
    # approach 2 from above, e.g. 2.10, 2.05 for rho_inf = 0 nonlinear), 0.1 allows for the
    # remaining higher-order terms
    assert abs(slopes[-1] - 2.0) < 0.1, (errors, slopes)


def test_central_difference_second_order():
    problem = LinearProblem(np.array([[M_]]), np.array([[K_]]), None,
                            lambda t: np.array([np.sin(3.0 * t)]))
    rhs = lambda t, y: [y[1], (np.sin(3 * t) - K_ * y[0]) / M_]
    ref = solve_ivp(rhs, (0, T_END), [1.0, 0.0], method="DOP853", rtol=1e-13, atol=1e-14,
                    dense_output=True).sol
    errors = []
    for n in STEPS:
        sol = integrate(CentralDifference(), problem, 0.0, T_END, [1.0], [0.0], T_END / n)
        errors.append(np.max(np.abs(sol.q[:, 0] - ref(sol.t)[0])))
    assert abs(_slopes(errors)[-1] - 2.0) < 0.1, errors    # same reason as above
