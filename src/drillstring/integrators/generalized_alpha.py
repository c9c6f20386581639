"""Generalized-alpha time integration (Chung & Hulbert 1993) with Newton-Raphson per step.

Balance enforced at each step (seed 000 eq. 12 with delta_r = eta_r = alpha_f, the usual choice):

    M [(1 - am) a_{n+1} + am a_n] + (1 - af) g(t_{n+1}, q_{n+1}, v_{n+1}) + af g(t_n, q_n, v_n) = 0

with the Newmark relations (seed 000 eqs. 13-14; epsilon_r = 1/2 - beta, mu_r = 1 - gamma)

    q_{n+1} = q_n + h v_n + h^2 [(1/2 - beta) a_n + beta a_{n+1}]
    v_{n+1} = v_n + h [(1 - gamma) a_n + gamma a_{n+1}].

The unknown iterated is q_{n+1} (seed 000 eq. 15) with iteration matrix

    S = (1 - am)/(beta h^2) M + (1 - af) gamma/(beta h) C + (1 - af) K.

Chung-Hulbert parameters from the high-frequency spectral radius rho_inf in [0, 1]:
am = (2 rho - 1)/(rho + 1), af = rho/(rho + 1), gamma = 1/2 - am + af, beta = (1 - am + af)^2 / 4.
Special cases: Newmark (am = af = 0; average acceleration beta = 1/4, gamma = 1/2) and HHT-alpha
(am = 0, af = alpha in [0, 1/3], gamma = 1/2 + alpha, beta = (1 + alpha)^2/4; Hilber's alpha is -af).

Optional problem hooks for speed: ``iteration_matrix(t, q, v, cM, cC, cK)`` assembles S itself,
``force_inertia(t, q, v, a)`` returns (g, M a) from one pass; the M a_{n+1} of a converged step is
kept with the factorization for the next step's am M a_n. ``balance(t, x, c0, q_n, v_tilde, bh2,
gh, Ma_n, f_n, cm, cf)`` (when not None) does all of one Newton iterate's evaluation in one call,
:func:`kinematics`, the forces and :func:`balance` together, and returns what they return:
(R, ‖R‖, R_ref, g, a, v, q, M a).
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field, replace

import numpy as np
from numba import njit

from drillstring.errors import CaseError, ConvergenceError
from drillstring.integrators.base import (IntegratorState, NewtonOptions, StepControl, StepStatus,
                                          check_dt)
from drillstring.integrators.linalg import Factorization, combine

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class _StepCache:
    """What a converged substep of size h leaves for the next, valid while the state's ``a`` is
    the array ``a``: its factorization (or None), M a (for the next step's α_m M a_n) and the
    acceleration before it (for the extrapolated predictor)."""

    fact: object
    a: np.ndarray
    Ma: np.ndarray
    a_prev: np.ndarray
    h: float

    def checkpoint(self) -> dict:
        """Plain arrays of the cache (``a`` is the state's own): with them a resumed run's next
        step starts from the same factorization and predictor as the run that goes on."""
        d = {"Ma": self.Ma.copy(), "a_prev": self.a_prev.copy(), "h": float(self.h)}
        if self.fact is not None:
            d["fact"] = self.fact.to_arrays()
        return d

    @classmethod
    def from_checkpoint(cls, d: dict, a: np.ndarray) -> "_StepCache":
        """The cache saved by :meth:`checkpoint`, valid for the state whose acceleration is ``a``."""
        fact = Factorization.from_arrays(d["fact"]) if "fact" in d else None
        return cls(fact, a, np.asarray(d["Ma"], float), np.asarray(d["a_prev"], float), float(d["h"]))


@njit(cache=True)
def _predict(v_n, a_n, h, beta, gamma, a_prev):
    """c0 = h v + h²(½ − β) a, ṽ = v + h(1 − γ) a and the constant-acceleration predictor
    x = h v + ½ h² a of the step increment; with a_prev (not empty) the
    extrapolated one, x + β h² (a_n − a_prev) (a_{n+1} ≈ 2 a_n − a_{n−1})."""
    n = v_n.shape[0]
    c0 = np.empty(n)
    vt = np.empty(n)
    x = np.empty(n)
    _predict_into(v_n, a_n, h, beta, gamma, a_prev, c0, vt, x)
    return c0, vt, x


@njit(cache=True)
def _predict_into(v_n, a_n, h, beta, gamma, a_prev, c0, vt, x):
    """:func:`_predict` into the caller's c0, vt, x (n,)."""
    n = v_n.shape[0]
    cb = h * h * (0.5 - beta)
    cg = h * (1.0 - gamma)
    ch = 0.5 * h * h
    ce = beta * h * h
    # one sweep per output: a loop writing three arrays needs more run-time overlap checks than
    # LLVM's vectorizer allows and stays scalar (the same operations per entry either way)
    for i in range(n):
        c0[i] = h * v_n[i] + cb * a_n[i]
    for i in range(n):
        vt[i] = v_n[i] + cg * a_n[i]
    if a_prev.shape[0] == n:
        for i in range(n):
            x[i] = h * v_n[i] + ch * a_n[i] + ce * (a_n[i] - a_prev[i])
    else:
        for i in range(n):
            x[i] = h * v_n[i] + ch * a_n[i]


@njit(cache=True, fastmath={"reassoc", "contract"})
def _update(x, d_neg, lam):
    """x − λ d_neg and ‖d_neg‖ (d_neg = S⁻¹R, the Newton correction with its sign flipped; the
    sum reassociated so that it vectorizes, NaN and inf still propagate)."""
    out = np.empty(x.shape[0])
    return out, _update_into(x, d_neg, lam, out)


@njit(cache=True, fastmath={"reassoc", "contract"})
def _update_into(x, d_neg, lam, out):
    """:func:`_update` into the caller's out (n,), which must not overlap x or d_neg (the
    vectorized sum's run-time overlap check would fall back to the serial sum); returns
    ‖d_neg‖."""
    n = x.shape[0]
    s = 0.0
    for i in range(n):
        out[i] = x[i] - lam * d_neg[i]
        s += d_neg[i] * d_neg[i]
    return np.sqrt(s)


@njit(cache=True)
def kinematics_into(x, c0, q_n, v_tilde, bh2, gh, a, v, q):
    """a = (x − c0)/(β h²), v = ṽ + γ h a, q = q_n + x into a, v, q: a sweep per output, so
    that each vectorizes (see :func:`_predict_into`)."""
    n = x.shape[0]
    for i in range(n):
        a[i] = (x[i] - c0[i]) / bh2
    for i in range(n):
        v[i] = v_tilde[i] + gh * a[i]
    for i in range(n):
        q[i] = q_n[i] + x[i]


@njit(cache=True)
def kinematics(x, c0, q_n, v_tilde, bh2, gh):
    """a = (x − c0)/(β h²), v = ṽ + γ h a, q = q_n + x in one sweep (the Newton loop's vectors)."""
    n = x.shape[0]
    a = np.empty(n)
    v = np.empty(n)
    q = np.empty(n)
    kinematics_into(x, c0, q_n, v_tilde, bh2, gh, a, v, q)
    return a, v, q


@njit(cache=True, fastmath={"reassoc", "contract"})
def balance_into(Ma, Ma_n, g, f_n, cm, cf, R):
    """R = cm M a + Ma_n + cf g + f_n into R; returns ‖R‖ (inf if not finite) and the reference
    max(‖inertia‖, ‖forces‖).

    The sums of squares are reassociated (``fastmath`` reassoc/contract, no finite-math
    assumption) so that they vectorize: a serial sum over 2 500 unknowns cost as much as the
    rest of the sweep."""
    n = g.shape[0]
    si = 0.0
    sf = 0.0
    sr = 0.0
    for k in range(n):
        inertia = cm * Ma[k] + Ma_n[k]
        forces = cf * g[k] + f_n[k]
        r = inertia + forces
        R[k] = r
        si += inertia * inertia
        sf += forces * forces
        sr += r * r
    nR = np.sqrt(sr) if np.isfinite(sr) else np.inf    # a non-finite R[k] makes sr non-finite
    return nR, np.sqrt(max(si, sf))


@njit(cache=True)
def balance(Ma, Ma_n, g, f_n, cm, cf):
    """R = cm M a + Ma_n + cf g + f_n, ‖R‖ (inf if not finite) and the reference max(‖inertia‖,
    ‖forces‖) (:func:`balance_into`)."""
    R = np.empty(g.shape[0])
    nR, ref = balance_into(Ma, Ma_n, g, f_n, cm, cf, R)
    return R, nR, ref


_NONE = np.zeros(0)


def _norm(x):
    """‖x‖₂ computed as np.linalg.norm does for a real vector (√(x·x)), without its dispatch."""
    return math.sqrt(x.dot(x))


@dataclass(frozen=True)
class GeneralizedAlpha:
    """Generalized-alpha parameters (dimensionless) and the Newton / step-control options.

    Build with ``chung_hulbert(rho_inf)``, ``newmark()`` or ``hht(alpha)`` rather than by hand.
    ``predictor``: the Newton start, "constant" acceleration or "extrapolated" (a_{n+1} ≈
    2 a_n − a_{n−1} after two substeps of the same size: on smooth motion more steps converge
    at the first correction; the tolerances, hence the accuracy, are the same).
    """

    alpha_m: float
    alpha_f: float
    beta: float
    gamma: float
    newton: NewtonOptions = field(default_factory=NewtonOptions)
    control: StepControl = field(default_factory=StepControl)
    predictor: str = "constant"

    def __post_init__(self):
        for name in ("alpha_m", "alpha_f", "beta", "gamma"):
            if not np.isfinite(getattr(self, name)):
                raise CaseError(f"integrator.{name}", getattr(self, name), "a finite number")
        if not (self.alpha_m < 1.0 and self.alpha_f < 1.0):
            raise CaseError("integrator.alpha_m/alpha_f", (self.alpha_m, self.alpha_f),
                            "both < 1 (the n+1 terms must carry weight)")
        if not self.beta > 0.0:
            raise CaseError("integrator.beta", self.beta, "a number > 0 (implicit scheme)")
        if self.predictor not in ("constant", "extrapolated"):
            raise CaseError("integrator.predictor", self.predictor, "'constant' or 'extrapolated'")

    # -- constructors -----------------------------------------------------------------------
    @classmethod
    def chung_hulbert(cls, rho_inf: float = 0.8, **options) -> "GeneralizedAlpha":
        """Second-order, unconditionally stable scheme with high-frequency spectral radius rho_inf."""
        if not (0.0 <= rho_inf <= 1.0):
            raise CaseError("integrator.rho_inf", rho_inf, "a number in [0, 1]")
        am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
        af = rho_inf / (rho_inf + 1.0)
        return cls(am, af, 0.25 * (1.0 - am + af) ** 2, 0.5 - am + af, **options)

    @classmethod
    def newmark(cls, beta: float = 0.25, gamma: float = 0.5, **options) -> "GeneralizedAlpha":
        """Newmark's method (default: average acceleration, energy conserving on linear models)."""
        return cls(0.0, 0.0, beta, gamma, **options)

    @classmethod
    def hht(cls, alpha: float | None = None, rho_inf: float | None = None,
            **options) -> "GeneralizedAlpha":
        """HHT-alpha with 0 <= alpha <= 1/3 (= -alpha of Hilber et al.), or given its rho_inf in [1/2, 1]."""
        if (alpha is None) == (rho_inf is None):
            raise CaseError("integrator.hht", (alpha, rho_inf), "exactly one of alpha, rho_inf")
        if rho_inf is not None:
            if not (0.5 <= rho_inf <= 1.0):
                raise CaseError("integrator.rho_inf", rho_inf, "a number in [1/2, 1] for HHT-alpha")
            alpha = (1.0 - rho_inf) / (1.0 + rho_inf)
        if not (0.0 <= alpha <= 1.0 / 3.0):
            raise CaseError("integrator.alpha", alpha, "a number in [0, 1/3] for HHT-alpha")
        return cls(0.0, alpha, 0.25 * (1.0 + alpha) ** 2, 0.5 + alpha, **options)

    # -- interface --------------------------------------------------------------------------
    @staticmethod
    def restore_cache(d: dict, a: np.ndarray):
        """The cache of a checkpoint (:meth:`IntegratorState.from_checkpoint`) for the state with
        acceleration ``a``; None if it does not fit that state (then the next step refactorizes)."""
        if not (np.shape(d.get("Ma")) == a.shape and np.shape(d.get("a_prev")) == a.shape):
            return None
        return _StepCache.from_checkpoint(d, a)

    def init(self, problem, t0: float, q0, v0, a0=None) -> IntegratorState:
        """State at t0; a0 = -M^{-1} g(t0, q0, v0) unless given (M must then be invertible)."""
        q0 = np.array(q0, dtype=float)
        v0 = np.array(v0, dtype=float)
        if q0.shape != (problem.n_dof,) or v0.shape != (problem.n_dof,):
            raise CaseError("initial state", (q0.shape, v0.shape),
                            f"q0 and v0 of shape ({problem.n_dof},)")
        g0 = np.asarray(problem.force(t0, q0, v0), dtype=float)
        if a0 is None:
            a0 = Factorization(problem.mass()).solve(-g0)
        return IntegratorState(float(t0), q0, v0, np.array(a0, dtype=float), g0)

    def step(self, problem, state: IntegratorState, dt: float):
        """Advance by exactly dt (s), in substeps that shrink on failure and grow back after."""
        dt = check_dt(dt)
        ctl = self.control
        h = dt if state.h is None else min(state.h, dt)
        n_ok = state.n_ok
        n_sub = n_rej = n_it = n_fac = 0
        h_min = np.inf
        t0 = state.t
        elapsed = 0.0           # summed substeps; exact dt when one substep covers the step
        while True:
            remaining = dt - elapsed
            if remaining <= 1e-12 * dt:
                break
            # land exactly on t_end; avoid leaving a sliver behind
            h_try = remaining if h >= remaining * (1.0 - 1e-9) else min(h, remaining)
            if remaining - h_try < 1e-3 * h_try:
                h_try = remaining
            new, it, fac = self._attempt(problem, state, h_try)
            n_it += it
            n_fac += fac
            if new is None:
                n_rej += 1
                h = h_try * ctl.shrink
                n_ok = 0
                log.debug("step rejected at t=%.6g s with h=%.3g s; retrying with %.3g s",
                          state.t, h_try, h)
                if h < ctl.min_fraction * dt:
                    raise ConvergenceError(
                        f"generalized-alpha: Newton did not converge at t = {state.t:.6g} s even with "
                        f"substep {h_try:.3g} s (requested {dt:.3g} s, {n_rej} rejections)")
                state = replace(state, cache=None)
                continue
            state = new
            elapsed += h_try
            n_sub += 1
            h_min = min(h_min, h_try)
            n_ok += 1
            if h < dt and n_ok >= ctl.grow_after:
                h = min(h * ctl.grow, dt)
                n_ok = 0
        # remember a reduced substep for the next call; at full size the next call starts at its dt
        state = replace(state, t=t0 + dt, h=h if h < dt else None, n_ok=n_ok)
        return state, StepStatus(n_sub, n_rej, n_it, n_fac, float(h_min))

    # -- one Newton solve over a substep h ---------------------------------------------------
    def _attempt(self, problem, s: IntegratorState, h: float):
        """Newton on the step increment x = q_{n+1} - q_n (small numbers: less round-off in a).

        Returns (new state or None, iterations, factorizations).
        """
        am, af, beta, gamma = self.alpha_m, self.alpha_f, self.beta, self.gamma
        opt = self.newton
        M = problem.mass()
        t1 = s.t + h
        # a_{n+1} = (x - c0) / (beta h^2), v_{n+1} = v_tilde + gamma h a_{n+1}; x: predictor
        cached = s.cache if isinstance(s.cache, _StepCache) else None
        extrapolate = (self.predictor == "extrapolated" and cached is not None and cached.a is s.a
                       and cached.h == h)
        c0, v_tilde, x = _predict(s.v, s.a, h, beta, gamma, cached.a_prev if extrapolate else _NONE)
        cM = (1.0 - am) / (beta * h * h)
        cC = (1.0 - af) * gamma / (beta * h)
        cK = 1.0 - af
        Ma_n = am * (cached.Ma if cached is not None and cached.a is s.a else np.asarray(M @ s.a, dtype=float))
        assemble = getattr(problem, "iteration_matrix", None)   # optional fast assembly hook
        fused = getattr(problem, "force_inertia", None)          # optional (g, M a) in one pass
        fused_balance = getattr(problem, "balance", None)        # optional: the whole evaluation
        f_n = af * s.force
        bh2, gh = beta * h * h, gamma * h

        def evaluate(x):
            if fused_balance is not None:
                return fused_balance(t1, x, c0, s.q, v_tilde, bh2, gh, Ma_n, f_n, 1.0 - am, 1.0 - af)
            a, v, q = kinematics(x, c0, s.q, v_tilde, beta * h * h, gamma * h)
            if fused is not None:
                g, Ma = fused(t1, q, v, a)
            else:
                g, Ma = np.asarray(problem.force(t1, q, v), dtype=float), np.asarray(M @ a, dtype=float)
            R, nR, ref = balance(Ma, Ma_n, g, f_n, 1.0 - am, 1.0 - af)
            return R, nR, ref, g, a, v, q, Ma

        def factorize(x):
            _, v, q = kinematics(x, c0, s.q, v_tilde, beta * h * h, gamma * h)
            if assemble is not None:
                S = assemble(t1, q, v, cM, cC, cK)
            else:
                S = combine([(cM, M), (cC, problem.tangent_damping(t1, q, v)),
                             (cK, problem.tangent_stiffness(t1, q, v))])
            return Factorization(S, tag=h)

        R, nR, ref, g, a, v, q, Ma = evaluate(x)
        if not np.isfinite(nR):
            return None, 0, 0
        n_fac = 0
        fact = cached.fact if (opt.reuse_factorization and cached is not None and cached.fact is not None
                               and abs(cached.fact.tag - h) <= 1e-12 * h) else None
        fresh = fact is None
        if fact is None:
            fact = factorize(x)
            n_fac += 1
        prev = np.inf
        n_stuck = 0
        it = 0
        while it < opt.max_iter:
            it += 1
            d_neg = fact.solve(R)          # the correction is −S⁻¹R
            x_new, nd = _update(x, d_neg, 1.0)
            if not np.isfinite(nd):
                return None, it, n_fac
            lam = 1.0
            trial = evaluate(x_new)
            if trial[1] > nR:
                if not fresh:
                    # a stale tangent made things worse: rebuild it here and redo the iteration
                    fact = factorize(x)
                    n_fac += 1
                    fresh = True
                    prev = np.inf
                    continue
                if opt.line_search:
                    for _ in range(opt.max_backtracks):
                        lam *= 0.5
                        x_new = _update(x, d_neg, lam)[0]
                        trial = evaluate(x_new)
                        if trial[1] < nR:
                            break
                    else:
                        n_stuck += 1
                if not np.isfinite(trial[1]) or n_stuck > 3:
                    return None, it, n_fac
            x = x_new
            R, nR, ref, g, a, v, q, Ma = trial
            if (lam * nd <= opt.rtol_q * _norm(q) + opt.atol_q
                    and nR <= opt.rtol_r * ref + opt.atol_r):
                cache = _StepCache(fact if opt.reuse_factorization else None, a, Ma, s.a, h)
                return IntegratorState(t1, q, v, a, g, s.h, s.n_ok, cache), it, n_fac
            ratio = nd / prev if np.isfinite(prev) and prev > 0.0 else 0.0
            prev = nd
            fresh = False
            if not opt.reuse_factorization or ratio > opt.refactor_ratio:
                # full Newton, or slow contraction of modified Newton: fresh tangent at this iterate
                fact = factorize(x)
                n_fac += 1
                fresh = True
                prev = np.inf
        return None, it, n_fac
