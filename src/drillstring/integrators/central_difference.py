"""Explicit central-difference integration (velocity form) with a stable-step estimate.

    v_{n+1/2} = v_n + h/2 a_n
    q_{n+1}   = q_n + h v_{n+1/2}
    a_{n+1}   = -M^{-1} g(t_{n+1}, q_{n+1}, v_{n+1/2})     (velocity lagged half a step)
    v_{n+1}   = v_{n+1/2} + h/2 a_{n+1}

Second order for undamped problems, conditionally stable: h <= 2/omega_max, where omega_max^2 is
the largest eigenvalue of K u = omega^2 M u (K the tangent stiffness). A diagonal (lumped) mass makes
each step a vector division; any other mass is factorized once.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from drillstring.errors import CaseError
from drillstring.integrators.base import IntegratorState, StepStatus, TimeStepError, check_dt
from drillstring.integrators.linalg import Factorization, diagonal_if_diagonal

log = logging.getLogger(__name__)


def _start_vector(n: int) -> np.ndarray:
    """A fixed, generic Lanczos start vector (every mode present, the same in every run)."""
    return np.random.default_rng(20261212).standard_normal(n)


def max_frequency(K, M, tol: float = 1e-4) -> float:
    """Largest circular frequency omega_max (rad/s) of K u = omega^2 M u (M positive definite).

    Small systems (n <= 64): dense eigvalsh, exact. Otherwise Lanczos (ARPACK) for the largest
    eigenvalue, on M^{-1/2} K M^{-1/2} for a diagonal mass and on the generalized problem
    otherwise. The Ritz value theta approaches the extreme eigenvalue from below; ARPACK runs to a
    hundredth of tol (its residual test bounds the distance to an eigenvalue, and the top of a
    long chain's spectrum is a tight cluster: at tol itself a random start once stopped 1.2e-5
    below lambda_max) from a fixed start vector (reproducible), and theta (1 + tol) is returned,
    so a stable step from it errs on the safe side; for a diagonal mass it is capped by the
    Gershgorin bound max_i sum_j |K_ij| / m_i, which is never below lambda_max.
    """
    n = M.shape[0]
    d = diagonal_if_diagonal(M)
    if n <= 64:
        Kd = K.toarray() if sp.issparse(K) else np.asarray(K, float)
        Md = M.toarray() if sp.issparse(M) else np.asarray(M, float)
        return float(np.sqrt(max(sla.eigvalsh(Kd, Md)[-1], 0.0)))
    Ks = sp.csr_matrix(K) if sp.issparse(K) else sp.csr_matrix(np.asarray(K, float))
    if d is not None:
        if np.any(d <= 0.0):
            raise CaseError("mass", "diagonal with entries <= 0", "a positive definite mass matrix")
        s = 1.0 / np.sqrt(d)
        A = sp.diags(s) @ Ks @ sp.diags(s)
        lam = spla.eigsh(A, k=1, which="LA", tol=0.01 * tol, v0=_start_vector(n),
                         return_eigenvectors=False)[0] * (1.0 + tol)
        gersh = float(np.max(np.asarray(abs(Ks).sum(axis=1)).ravel() / d))
        lam = min(lam, gersh)
    else:
        fac = Factorization(M)
        Minv = spla.LinearOperator((n, n), matvec=fac.solve, dtype=float)
        lam = spla.eigsh(Ks, k=1, M=M, Minv=Minv, which="LA", tol=0.01 * tol, v0=_start_vector(n),
                         return_eigenvectors=False)[0] * (1.0 + tol)
    return float(np.sqrt(max(lam, 0.0)))


@dataclass(frozen=True)
class CentralDifference:
    """Explicit central differences.

    safety: fraction of the stability limit 2/omega_max allowed for a step; check_stability: raise
    TimeStepError from ``step`` when dt exceeds safety * 2/omega_max (omega_max from the tangent
    stiffness at the initial state; for stiffening models re-check with ``stable_step``). The state's
    ``h`` holds that limit 2/omega_max (s) for this solver; its ``cache`` the mass solve.
    """

    safety: float = 0.9
    check_stability: bool = True

    def __post_init__(self):
        if not (0.0 < self.safety <= 1.0):
            raise CaseError("integrator.safety", self.safety, "a number in (0, 1]")

    def stable_step(self, problem, t: float, q, v) -> float:
        """Stability limit 2/omega_max (s) at (t, q, v), without the safety factor."""
        w = max_frequency(problem.tangent_stiffness(t, q, v), problem.mass())
        return np.inf if w == 0.0 else 2.0 / w

    def init(self, problem, t0: float, q0, v0) -> IntegratorState:
        q0 = np.array(q0, dtype=float)
        v0 = np.array(v0, dtype=float)
        if q0.shape != (problem.n_dof,) or v0.shape != (problem.n_dof,):
            raise CaseError("initial state", (q0.shape, v0.shape),
                            f"q0 and v0 of shape ({problem.n_dof},)")
        M = problem.mass()
        d = diagonal_if_diagonal(M)
        solve = (lambda b, d=d: b / d) if d is not None else Factorization(M).solve
        g0 = np.asarray(problem.force(t0, q0, v0), dtype=float)
        h_stable = self.stable_step(problem, t0, q0, v0) if self.check_stability else np.inf
        return IntegratorState(float(t0), q0, v0, solve(-g0), g0, h=h_stable,
                               cache=solve)

    def step(self, problem, state: IntegratorState, dt: float):
        dt = check_dt(dt)
        if self.check_stability and state.h is not None and dt > self.safety * state.h:
            raise TimeStepError("dt", dt, f"<= {self.safety * state.h:.4g} s for the explicit "
                                f"central-difference method ({self.safety} x 2/omega_max, "
                                f"omega_max = {2.0 / state.h:.4g} rad/s)")
        solve = state.cache
        if solve is None:       # restarted from a checkpoint
            M = problem.mass()
            d = diagonal_if_diagonal(M)
            solve = (lambda b, d=d: b / d) if d is not None else Factorization(M).solve
        v_half = state.v + 0.5 * dt * state.a
        q = state.q + dt * v_half
        t1 = state.t + dt
        g = np.asarray(problem.force(t1, q, v_half), dtype=float)
        a = solve(-g)
        v = v_half + 0.5 * dt * a
        new = replace(state, t=t1, q=q, v=v, a=a, force=g, cache=solve)
        return new, StepStatus(1, 0, 0, 0, dt)
