"""Time runs of the torsional model and what they record."""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np

from drillstring.errors import CaseError
from drillstring.integrators import GeneralizedAlpha, NewtonOptions
from drillstring.integrators.base import check_dt
from drillstring.torsion.model import TorsionModel

log = logging.getLogger(__name__)


@dataclass
class TorsionResult:
    """Time series (SI): t (s), surface_torque (N*m), top_speed and bit_speed (rad/s) every step;
    profiles every ``profile_every`` steps: profile_t (s), speed (nt, n+1) rad/s, torque (nt, n) N*m
    along node_md / element mid-depths. Run statistics: steps, Newton iterations, factorizations,
    rejected substeps, wall time (s)."""

    t: np.ndarray
    surface_torque: np.ndarray
    top_speed: np.ndarray
    bit_speed: np.ndarray
    node_md: np.ndarray
    profile_t: np.ndarray
    speed: np.ndarray
    torque: np.ndarray
    n_steps: int
    n_iter: int
    n_factorizations: int
    n_rejected: int
    wall_time: float


def simulate(model: TorsionModel, t_end: float, dt: float, solver=None,
             profile_every: int = 0) -> TorsionResult:
    """Run from rest (untwisted, still) to ``t_end`` (s) with steps ``dt`` (s).

    solver: a ``drillstring.integrators`` solver. Default: generalized-alpha, rho_inf = 0.8, with
    full Newton: the friction tangent changes by orders of magnitude where a node sticks or slips,
    and on Well B reusing it took 9.3 instead of 4.8 iterations per step and 43 rejected substeps
    in 20 s, for the same wall time (a tridiagonal factorization is cheap).
    profile_every: keep speed and torque along the string every that many steps (0: never).
    """
    dt = check_dt(dt)
    if not (t_end > 0.0 and np.isfinite(t_end)):
        raise CaseError("simulation.duration", t_end, "a finite duration > 0 s")
    if profile_every < 0:
        raise CaseError("simulation.profile_every", profile_every, "an integer >= 0")
    if solver is None:
        solver = GeneralizedAlpha.chung_hulbert(0.8, newton=NewtonOptions(reuse_factorization=False))
    n = int(np.ceil(t_end / dt - 1e-9))
    q0, v0 = model.initial_state()
    state = solver.init(model, 0.0, q0, v0)
    t = np.empty(n + 1)
    torque, top, bit = np.empty(n + 1), np.empty(n + 1), np.empty(n + 1)
    prof_t, prof_w, prof_tq = [], [], []

    def record(k, s):
        t[k] = s.t
        _, w, _ = model.full(s.t, s.q, s.v)
        torque[k] = model.surface_torque(s.t, s.q, s.v, s.a)
        top[k], bit[k] = w[0], w[-1]
        if profile_every and k % profile_every == 0:
            prof_t.append(s.t)
            prof_w.append(w.copy())
            prof_tq.append(model.element_torque(s.t, s.q, s.v))

    record(0, state)
    n_it = n_fac = n_rej = 0
    wall = time.perf_counter()
    for k in range(1, n + 1):
        h = min(dt, t_end - state.t) if k == n else dt
        state, status = solver.step(model, state, h)
        n_it += status.n_iter
        n_fac += status.n_factorizations
        n_rej += status.n_rejected
        record(k, state)
    wall = time.perf_counter() - wall
    log.info("torsion run: %d steps, %d Newton iterations, %d factorizations, %d rejections, "
             "%.2f s wall (%.1f x real time)", n, n_it, n_fac, n_rej, wall, t_end / max(wall, 1e-12))
    n_md = model.string.node_md
    width = n_md.size
    return TorsionResult(t, torque, top, bit, n_md, np.array(prof_t),
                         np.array(prof_w).reshape(-1, width),
                         np.array(prof_tq).reshape(-1, width - 1), n, n_it, n_fac, n_rej, wall)
