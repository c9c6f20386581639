"""Central differences: the stable-step estimate and the stability limit 2/omega_max."""
import numpy as np
import pytest

from drillstring.integrators import (CentralDifference, LinearProblem, TimeStepError, integrate,
                                     max_frequency)
from drillstring.errors import CaseError

from integrators_helpers import chain, chain_frequencies


def test_max_frequency_dense_branch_is_exact():
    K, M = chain(30)
    assert max_frequency(K, M) == pytest.approx(chain_frequencies(30).max(), rel=1e-12)


@pytest.mark.parametrize("lumped", [True, False])
def test_max_frequency_lanczos_errs_on_the_safe_side(lumped):
    K, M = chain(400, lumped=lumped)
    import scipy.linalg as sla
    exact = np.sqrt(sla.eigvalsh(K.toarray(), M.toarray())[-1])
    if lumped:
        assert exact == pytest.approx(chain_frequencies(400).max(), rel=1e-10)
    # Ritz value within tol = 1e-4 of lambda, inflated by (1 + tol): omega within [exact, 1 + 1e-4]
    w = max_frequency(K, M, tol=1e-4)
    assert exact * (1 - 1e-12) <= w <= exact * (1 + 1e-4)


def _growth(fraction):
    n = 80
    K, M = chain(n)
    problem = LinearProblem(M, K)
    h = fraction * 2.0 / chain_frequencies(n).max()
    rng = np.random.default_rng(1)
    q0 = 1e-3 * rng.standard_normal(n)
    sol = integrate(CentralDifference(check_stability=False), problem, 0.0, 800 * h, q0,
                    np.zeros(n), h, save_every=800)
    return problem.energy(sol.q[-1], sol.v[-1]) / problem.energy(sol.q[0], sol.v[0])


def test_stable_just_below_limit():
    # 0.99 x 2/omega_max: all modes bounded; the discrete energy oscillates by a factor
    # 1/(1 - (omega h/2)^2) ~ 50 for the top mode at most, never grows without bound
    assert _growth(0.99) < 100.0


def test_unstable_just_above_limit():
    # 1.01 x 2/omega_max: the top mode grows by |lambda| = 1.33 per step (root of
    # l^2 - (2 - (omega h)^2) l + 1 = 0); after 800 steps the energy is up by ~1e198
    assert _growth(1.01) > 1e20


def test_step_above_limit_is_a_clear_error():
    K, M = chain(50)
    problem = LinearProblem(M, K)
    limit = 2.0 / chain_frequencies(50).max()
    solver = CentralDifference(safety=0.9)
    state = solver.init(problem, 0.0, np.zeros(50), np.zeros(50))
    assert state.h == pytest.approx(limit, rel=1e-7)
    solver.step(problem, state, 0.85 * limit)              # fine
    with pytest.raises(TimeStepError, match="dt") as err:
        solver.step(problem, state, 0.95 * limit)
    assert isinstance(err.value, CaseError)
    with pytest.raises(TimeStepError):
        solver.step(problem, state, -1.0)
