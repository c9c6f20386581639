"""Energy balance of an undamped chain; modified-Newton reuse; step rejection and regrowth."""
import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import solve_ivp

from drillstring.errors import ConvergenceError
from drillstring.integrators import (GeneralizedAlpha, LinearProblem, NewtonOptions, integrate)

from integrators_helpers import chain, chain_frequencies


def test_newmark_conserves_energy_of_undamped_chain():
    K, M = chain(60, lumped=False)
    problem = LinearProblem(M, K)
    rng = np.random.default_rng(0)
    q0, v0 = 1e-3 * rng.standard_normal(60), 1e-2 * rng.standard_normal(60)
    w_max = chain_frequencies(60).max()
    dt = 5.0 / w_max                       # omega_max dt = 5: far above any explicit limit
    sol = integrate(GeneralizedAlpha.newmark(), problem, 0.0, 2000 * dt, q0, v0, dt)
    E = np.array([problem.energy(q, v) for q, v in zip(sol.q, sol.v)])
    # the trapezoidal rule conserves the quadratic energy exactly; what is left is the Newton
    # tolerance (rtol 1e-8 on displacement increments) and round-off over 2000 steps
    assert np.max(np.abs(E / E[0] - 1.0)) < 1e-9
    assert sol.n_factorizations == 1        # linear model, fixed step: one LU for the whole run


def test_generalized_alpha_dissipates_high_modes_only():
    K, M = chain(60, lumped=False)
    problem = LinearProblem(M, K)
    w = chain_frequencies(60)
    dt = 5.0 / w.max()
    _, modes = scipy.linalg.eigh(K.toarray(), M.toarray())
    low, high = modes[:, 0], modes[:, -1]    # mode shapes, M-normalized
    solver = GeneralizedAlpha.chung_hulbert(0.5)
    n = 50
    e_low = integrate(solver, problem, 0.0, n * dt, low, 0 * low, dt).final_state
    e_high = integrate(solver, problem, 0.0, n * dt, high, 0 * high, dt).final_state
    E = lambda s: problem.energy(s.q, s.v)
    E0_low, E0_high = problem.energy(low, 0 * low), problem.energy(high, 0 * high)
    # Omega = w_1 dt = 0.13: theory gives a radius 1 - O(Omega^3), energy loss < 1e-3 over 50 steps
    assert E(e_low) / E0_low > 0.999
    # Omega = 5 with rho_inf = 0.5: radius ~0.55 per step, energy down by far more than 1e6
    assert E(e_high) / E0_high < 1e-6


class Duffing:
    n_dof = 1

    def mass(self):
        return np.array([[1.0]])

    def force(self, t, q, v):
        return np.array([0.2 * v[0] + 40.0 * q[0] + 300.0 * q[0] ** 3 - 5.0 * np.sin(4.0 * t)])

    def tangent_stiffness(self, t, q, v):
        return np.array([[40.0 + 900.0 * q[0] ** 2]])

    def tangent_damping(self, t, q, v):
        return np.array([[0.2]])


def test_modified_newton_reuses_factorization_and_agrees_with_full_newton():
    full = GeneralizedAlpha.chung_hulbert(0.8, newton=NewtonOptions(reuse_factorization=False,
                                                                     rtol_q=1e-11))
    modified = GeneralizedAlpha.chung_hulbert(0.8, newton=NewtonOptions(rtol_q=1e-11))
    a = integrate(full, Duffing(), 0.0, 5.0, [0.5], [0.0], 0.005)
    b = integrate(modified, Duffing(), 0.0, 5.0, [0.5], [0.0], 0.005)
    # both solve the same nonlinear step equations to rtol 1e-11 on the increments
    np.testing.assert_allclose(b.q, a.q, rtol=0, atol=1e-8)
    assert a.n_factorizations >= a.n_iter            # full Newton: a fresh tangent per iteration
    assert b.n_factorizations < 0.2 * b.n_iter        # modified: the LU is mostly reused


class Barrier:
    """m a + k q / (1 - q^2) = 0: a spring that hardens to infinity at |q| = 1.

    The force is undefined (NaN) at |q| >= 1, where a large step's Newton iterate lands, which
    forces the step controller to reject and retry smaller.
    """

    n_dof = 1

    def mass(self):
        return np.array([[1.0]])

    def force(self, t, q, v):
        x = q[0]
        return np.array([x / (1.0 - x * x) if abs(x) < 1.0 else np.nan])

    def tangent_stiffness(self, t, q, v):
        x = q[0]
        return np.array([[(1.0 + x * x) / (1.0 - x * x) ** 2 if abs(x) < 1.0 else np.nan]])

    def tangent_damping(self, t, q, v):
        return None


def test_step_rejection_and_regrowth():
    solver = GeneralizedAlpha.chung_hulbert(0.9)
    dt = 0.1
    state = solver.init(Barrier(), 0.0, [0.0], [2.0])   # energy 2: turns at q = 0.9908
    rhs = lambda t, y: [y[1], -y[0] / (1 - y[0] ** 2)]
    ref = solve_ivp(rhs, (0, 6.0), [0.0, 2.0], method="DOP853", rtol=1e-12, atol=1e-12,
                    dense_output=True).sol
    log, err_first_hit = [], 0.0
    while state.t < 6.0 - 1e-9:
        state, status = solver.step(Barrier(), state, dt)
        log.append((status.n_rejected, status.n_substeps, state.h))
        if state.t <= 1.2:
            err_first_hit = max(err_first_hit, abs(state.q[0] - ref(state.t)[0]))
    assert sum(r for r, _, _ in log) > 0                      # the barrier forced rejections
    assert any(n > 1 for _, n, _ in log)                      # covered by smaller substeps
    assert log[-1][2] is None                                 # and the step grew back to dt
    # through the first approach to the barrier (t <= 1.2 s) the error is that of a second-order
    # scheme at this step: 0.083 measured, 0.060 with dt/2 and no rejection; 0.12 is the margin
    assert err_first_hit < 0.12
    # energy 0.5 v^2 - 0.5 ln(1 - q^2) = 2 is kept to the small dissipation of rho_inf = 0.9
    # (measured 1.996 after 6 s; 1 % margin) and q stays inside the barrier
    q, v = state.q[0], state.v[0]
    assert abs(q) < 1.0
    assert 0.5 * v * v - 0.5 * np.log(1 - q * q) == pytest.approx(2.0, rel=1e-2)


class Poisoned(Duffing):
    def force(self, t, q, v):
        return super().force(t, q, v) if t < 0.5 else np.array([np.nan])


def test_unrecoverable_step_raises_convergence_error():
    with pytest.raises(ConvergenceError, match="did not converge"):
        integrate(GeneralizedAlpha.chung_hulbert(0.8), Poisoned(), 0.0, 1.0, [0.1], [0.0], 0.1)


def test_restart_from_checkpoint_continues_the_same_run():
    solver = GeneralizedAlpha.chung_hulbert(0.7)
    s = solver.init(Duffing(), 0.0, [0.5], [0.0])
    for _ in range(40):
        s, _ = solver.step(Duffing(), s, 0.01)
    saved = s.checkpoint()
    a = s
    for _ in range(40):
        a, _ = solver.step(Duffing(), a, 0.01)
    b = type(s).from_checkpoint(saved)          # no factorization cache: rebuilt on demand
    for _ in range(40):
        b, _ = solver.step(Duffing(), b, 0.01)
    # same equations, same tolerances; only the reused-vs-fresh tangent of the first restarted
    # step differs, which moves the answer within the Newton tolerance (rtol 1e-8)
    assert b.t == pytest.approx(a.t, abs=1e-12)
    np.testing.assert_allclose(b.q, a.q, rtol=0, atol=1e-8)
