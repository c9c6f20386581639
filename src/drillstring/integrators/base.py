"""Common pieces of the time integrators: state, step status, options, the driver loop.

A solver is a frozen dataclass of parameters with two methods, in the style of diffrax:

    state = solver.init(problem, t0, q0, v0)
    state, status = solver.step(problem, state, dt)

The state carries everything needed to continue (time, q, v, a, the net force at the current time,
the substep size the step controller wants next, and an opaque factorization cache), so restart,
checkpointing and step rejection need no hidden memory. ``integrate`` is a convenience driver.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass, field, replace
from typing import Any, Callable

import numpy as np

from drillstring.errors import CaseError

log = logging.getLogger(__name__)


class TimeStepError(CaseError):
    """A requested time step the integrator cannot take (e.g. above an explicit stability limit)."""


@dataclass(frozen=True)
class IntegratorState:
    """Solver state at time ``t`` (SI units of the model).

    ``force`` is g(t, q, v), kept so the next step does not recompute it; ``h`` is the substep the
    step controller will try next (None: the requested step); ``n_ok`` counts converged substeps
    since ``h`` last changed; ``cache`` holds reusable factorizations (in a checkpoint only when asked for).
    """

    t: float
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    force: np.ndarray
    h: float | None = None
    n_ok: int = 0
    cache: Any = field(default=None, repr=False, compare=False)

    def checkpoint(self, cache: bool = False) -> dict:
        """Plain arrays enough to restart (the cache is rebuilt on demand). With ``cache`` the
        cache's own arrays too, where it has a ``checkpoint()`` (the generalized-α solver's): a
        run resumed there then takes the very iterations of the run that went on with it."""
        d = {"t": self.t, "q": self.q.copy(), "v": self.v.copy(), "a": self.a.copy(),
             "force": self.force.copy(), "h": np.nan if self.h is None else self.h,
             "n_ok": self.n_ok}
        if cache and callable(getattr(self.cache, "checkpoint", None)):
            d["cache"] = self.cache.checkpoint()
        return d

    @classmethod
    def from_checkpoint(cls, d: dict, restore_cache: Callable[[dict, np.ndarray], Any] | None = None
                        ) -> "IntegratorState":
        """The state of :meth:`checkpoint`; its saved cache, if any, rebuilt by ``restore_cache``
        (the solver's: (cache dict, the state's a) -> cache or None), else none."""
        h = float(d["h"])
        state = cls(t=float(d["t"]), q=np.asarray(d["q"], float), v=np.asarray(d["v"], float),
                    a=np.asarray(d["a"], float), force=np.asarray(d["force"], float),
                    h=None if np.isnan(h) else h, n_ok=int(d["n_ok"]))
        if restore_cache is not None and isinstance(d.get("cache"), dict):
            # the cache is valid while the state's a is its ``a`` (the same array)
            state = replace(state, cache=restore_cache(d["cache"], state.a))
        return state


@dataclass(frozen=True)
class StepStatus:
    """What one call of ``step`` did.

    n_substeps: accepted substeps taken to cover the requested step; n_rejected: substeps rejected
    and retried smaller; n_iter: Newton iterations (linear solves) over all tries; n_factorizations:
    tangent assemblies + LU factorizations; h_min: smallest accepted substep (s).
    """

    n_substeps: int = 1
    n_rejected: int = 0
    n_iter: int = 0
    n_factorizations: int = 0
    h_min: float = float("nan")


@dataclass(frozen=True)
class NewtonOptions:
    """Newton-Raphson controls for implicit steps.

    A step has converged when both tests pass:
    - displacement (seed 000 eq. 16): ||dq|| <= rtol_q * ||q_{n+1}|| + atol_q,
    - residual: ||R|| <= rtol_r * R_ref + atol_r, R_ref the larger of the inertia and force norms.
    ``atol_q`` (model units of q) and ``atol_r`` (units of force) keep the tests meaningful where q or
    the forces pass through zero. With ``reuse_factorization`` the iteration matrix is kept across
    iterations and steps (modified Newton) and rebuilt when the contraction ratio
    ||dq_k||/||dq_{k-1}|| exceeds ``refactor_ratio``, when the step size changes, when a stale
    tangent increases ||R||, or after a failure. With ``line_search`` a Newton update from a fresh
    tangent that increases ||R|| is halved up to ``max_backtracks`` times (regularized friction
    laws otherwise make Newton cycle between the two sides of the sign function).
    """

    max_iter: int = 25
    rtol_q: float = 1e-8
    atol_q: float = 1e-12
    rtol_r: float = 1e-8
    atol_r: float = 1e-9
    reuse_factorization: bool = True
    refactor_ratio: float = 0.1
    line_search: bool = True
    max_backtracks: int = 6

    def __post_init__(self):
        if self.max_iter < 1:
            raise CaseError("newton.max_iter", self.max_iter, "an integer >= 1")
        for name in ("rtol_q", "atol_q", "rtol_r", "atol_r"):
            val = getattr(self, name)
            if not (val >= 0.0 and np.isfinite(val)):
                raise CaseError(f"newton.{name}", val, "a finite number >= 0")
        if not (0.0 < self.refactor_ratio < 1.0):
            raise CaseError("newton.refactor_ratio", self.refactor_ratio, "a number in (0, 1)")


@dataclass(frozen=True)
class StepControl:
    """Rejection and regrowth of substeps inside a requested step.

    A substep that fails is retried at ``shrink`` times its size; after ``grow_after`` consecutive
    accepted substeps the size is multiplied by ``grow`` (never above the requested step). Below
    ``min_fraction`` of the requested step the integrator gives up with ConvergenceError.
    """

    shrink: float = 0.5
    grow: float = 2.0
    grow_after: int = 4
    min_fraction: float = 2.0 ** -12

    def __post_init__(self):
        if not (0.0 < self.shrink < 1.0):
            raise CaseError("step_control.shrink", self.shrink, "a number in (0, 1)")
        if not self.grow > 1.0:
            raise CaseError("step_control.grow", self.grow, "a number > 1")
        if self.grow_after < 1:
            raise CaseError("step_control.grow_after", self.grow_after, "an integer >= 1")
        if not (0.0 < self.min_fraction < 1.0):
            raise CaseError("step_control.min_fraction", self.min_fraction, "a number in (0, 1)")


@dataclass
class Solution:
    """Saved samples of an integration: t (n,), q, v, a (n, n_dof), plus summed step statistics."""

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    n_steps: int
    n_rejected: int
    n_iter: int
    n_factorizations: int
    final_state: IntegratorState


def check_dt(dt: float) -> float:
    """Validate a requested step (s)."""
    dt = float(dt)
    if not (dt > 0.0 and np.isfinite(dt)):
        raise TimeStepError("dt", dt, "a finite time step > 0 s")
    return dt


def integrate(solver, problem, t0: float, t1: float, q0, v0, dt: float, save_every: int = 1,
              callback: Callable[[IntegratorState, StepStatus], None] | None = None) -> Solution:
    """Integrate from t0 to t1 with fixed requested steps dt (s), saving every ``save_every`` steps.

    Memory grows with the number of *saved* samples only; pass a large ``save_every`` and a
    ``callback`` to stream results instead. The last step is shortened to land on t1.
    """
    dt = check_dt(dt)
    if not t1 > t0:
        raise CaseError("t_end", t1, f"a time after the start time {t0} s")
    if save_every < 1:
        raise CaseError("save_every", save_every, "an integer >= 1")
    state = solver.init(problem, t0, q0, v0)
    ts, qs, vs, as_ = [state.t], [state.q.copy()], [state.v.copy()], [state.a.copy()]
    n_steps = int(np.ceil((t1 - t0) / dt - 1e-9))
    tot = np.zeros(3, dtype=int)
    for k in range(n_steps):
        remaining = t1 - state.t
        h = dt if remaining > dt * (1.0 - 1e-9) else remaining     # keep dt bit-identical
        state, status = solver.step(problem, state, h)
        tot += (status.n_rejected, status.n_iter, status.n_factorizations)
        if callback is not None:
            callback(state, status)
        if (k + 1) % save_every == 0 or k == n_steps - 1:
            ts.append(state.t)
            qs.append(state.q.copy())
            vs.append(state.v.copy())
            as_.append(state.a.copy())
    return Solution(np.array(ts), np.array(qs), np.array(vs), np.array(as_), n_steps,
                    int(tot[0]), int(tot[1]), int(tot[2]), state)
