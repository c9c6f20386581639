"""Time integration of the lumped model.

Default: an adaptive Dormand-Prince 5(4) integrator (the method of scipy's ``RK45``), compiled
with numba together with the right-hand side, so a 20 s run has no Python overhead per step.
The kernel, :func:`drillstring.lumped.equations.dopri5`, lives beside the right-hand side
because numba's on-disk cache of a function does not notice edits of functions it calls from
*other* files. Step-size control is the standard one (RMS norm of the embedded 4th-order error
against ``atol + rtol |y|``, safety factor 0.9, step ratio in [0.2, 5]); output is taken at fixed sample times by ending steps on them. The contact switches
(wall contact, stabilizer contact, bit lift-off) are discontinuities in force: the embedded
error estimate sees them and rejects the straddling step, so the switching instant is resolved
to the tolerance. Friction uses the smooth law of :mod:`.equations`.

``method="scipy-<name>"`` (e.g. ``"scipy-LSODA"``, ``"scipy-Radau"``) runs the same compiled
right-hand side through :func:`scipy.integrate.solve_ivp` instead, as an independent check.
"""
from __future__ import annotations

import dataclasses
import logging

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import CaseError, ConvergenceError
from .equations import NSTATE, dopri5, rhs

__all__ = ["SolverOptions", "Solution", "integrate"]

log = logging.getLogger(__name__)


@dataclasses.dataclass(frozen=True)
class SolverOptions:
    """Integrator settings: tolerances (relative, absolute), output interval (s), method."""

    rtol: float = 1e-6
    atol: float = 1e-8
    dt_out: float = 1e-3
    max_steps: int = 50_000_000
    method: str = "dopri5"

    def __post_init__(self) -> None:
        for name in ("rtol", "atol", "dt_out"):
            if not getattr(self, name) > 0:
                raise CaseError(f"solver.{name}", getattr(self, name), "must be > 0")
        if not (self.method == "dopri5" or self.method.startswith("scipy-")):
            raise CaseError("solver.method", self.method, "'dopri5' or 'scipy-<solve_ivp method>'")


@dataclasses.dataclass(frozen=True)
class Solution:
    """Sampled trajectory: times (n,), states (n, 16), accepted and rejected step counts."""

    t: np.ndarray
    y: np.ndarray
    n_accepted: int
    n_rejected: int


def integrate(p_vec: np.ndarray, t_end: float, y0: np.ndarray | None = None,
              options: SolverOptions = SolverOptions()) -> Solution:
    """Integrate the lumped model from rest (or ``y0``) to ``t_end`` seconds.

    Raises :class:`ConvergenceError` when the step size collapses or the step budget is spent.
    """
    if not t_end > 0:
        raise CaseError("t_end", t_end, "must be > 0 s")
    n_out = int(round(t_end / options.dt_out))
    t_out = np.linspace(0.0, n_out * options.dt_out, n_out + 1)
    y0 = np.zeros(NSTATE) if y0 is None else np.asarray(y0, dtype=float)
    if options.method == "dopri5":
        Y, acc, rej, ok = dopri5(y0, t_out, p_vec, options.rtol, options.atol, options.max_steps)
        if not ok:
            raise ConvergenceError(f"lumped integration stopped at t = {t_out[len(Y) - 1]:.4g} s "
                                   f"after {acc} steps ({rej} rejected): step size collapsed or "
                                   f"max_steps = {options.max_steps} reached")
        log.info("dopri5: %d steps accepted, %d rejected", acc, rej)
        return Solution(t_out, Y, acc, rej)
    sol = solve_ivp(lambda t, y: rhs(t, y, p_vec), (0.0, t_out[-1]), y0,
                    method=options.method.removeprefix("scipy-"), t_eval=t_out,
                    rtol=options.rtol, atol=options.atol)
    if not sol.success:
        raise ConvergenceError(f"solve_ivp ({options.method}) failed: {sol.message}")
    return Solution(sol.t, sol.y.T.copy(), int(sol.nfev), 0)
