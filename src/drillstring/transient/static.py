"""Static equilibrium that starts a transient run (adapter: the FE package has no static solver yet).

Solves ``FEModel.static_residual(q, v_kin, λ) = 0`` by Newton–Raphson with a line search, in
two continuations: first the load factor λ (gravity, applied loads and the hole's pre-bend)
is raised from 0 to 1 while every node is held near the hole axis by a lateral spring k_g
(a long string is laterally almost unsupported until it reaches the wall, so Newton from the
axis would throw it metres away); then k_g is lowered by decades to zero and the string
settles onto the wall. Steps shrink when Newton fails and grow back when it converges. ``v_kin`` is the
kinematic velocity of the run (tripping speed on u, rotation on θx), so the wall friction of
the equilibrium already points the way the string will move.
"""
from __future__ import annotations

import logging

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import ConvergenceError

log = logging.getLogger(__name__)


def _lateral(model):
    red = model.asm.reduced_index
    nodes = np.arange(model.n_nodes)
    idx = np.concatenate([red[6 * nodes + 1], red[6 * nodes + 2]])
    return idx[idx >= 0]


def _newton(model, q, v_kin, lam, tol, max_iter, kg=0.0, lat=None):
    ref = np.linalg.norm(lam * (model.gravity_full + model.loads_full)[model.free]) + 1.0
    mask = np.zeros(model.n)
    if kg > 0:
        mask[lat] = kg
    spring = sp.diags(mask) if kg > 0 else None

    def residual(q):
        r = model.static_residual(q, v_kin, lam)
        return r + mask * q if kg > 0 else r

    r = residual(q)
    nr = np.linalg.norm(r)
    for it in range(max_iter):
        K = model.static_tangent(q, v_kin, lam)
        if spring is not None:
            K = K + spring
        try:
            dq = -spla.splu(K.tocsc()).solve(r)
        except RuntimeError:   # singular tangent
            return None, it
        step = 1.0
        for _ in range(12):   # backtracking on the residual norm
            q_try = q + step * dq
            r_try = residual(q_try)
            n_try = np.linalg.norm(r_try)
            if np.isfinite(n_try) and n_try < (1.0 - 1e-4 * step) * nr + 1e-12 * ref:
                break
            step *= 0.5
        else:
            return None, it
        q, r, nr = q_try, r_try, n_try
        if nr <= tol * ref and step * np.linalg.norm(dq) <= 1e-9 * (np.linalg.norm(q) + 1e-6):
            return q, it + 1
        if nr <= 1e-3 * tol * ref:
            return q, it + 1
    return None, max_iter


def solve_static(model, v_kin=None, tol=1e-8, max_iter=40, first_step=0.25, q0=None, k_hold=1e6):
    """Static state q (free DOFs) of ``model`` under its loads, with friction from ``v_kin``.

    ``k_hold`` (N/m per node) is the starting lateral holding spring of the continuation.
    Raises :class:`ConvergenceError` when a continuation step shrinks below 1e-4 of its range.
    """
    nf = model.n_nodes * 6
    v_kin = np.zeros(nf) if v_kin is None else np.asarray(v_kin, float)
    q = np.zeros(model.n) if q0 is None else np.array(q0, float)
    lat = _lateral(model)
    total = 0
    # 1) loads up with the holding spring
    lam, dlam = 0.0, first_step
    while lam < 1.0:
        target = min(1.0, lam + dlam)
        sol, it = _newton(model, q, v_kin, target, tol, max_iter, k_hold, lat)
        total += it
        if sol is None:
            dlam *= 0.5
            if dlam < 1e-4:
                raise ConvergenceError(f"static equilibrium: no convergence beyond load factor {lam:.4g}")
            continue
        q, lam = sol, target
        if it <= 6:
            dlam = min(2.0 * dlam, 1.0)
    # 2) release the holding spring by decades (log10 k from log10 k_hold down to -1, then 0)
    e, de = np.log10(k_hold), 1.0
    while True:
        target = e - de
        kg = 10.0 ** target if target > -1.0 else 0.0
        sol, it = _newton(model, q, v_kin, 1.0, tol, max_iter, kg, lat)
        total += it
        if sol is None:
            de *= 0.5
            if de < 1e-3:
                raise ConvergenceError(f"static equilibrium: no convergence releasing the holding spring "
                                       f"below {10 ** e:.3g} N/m")
            continue
        q, e = sol, target
        if kg == 0.0:
            break
        if it <= 8:
            de = min(2.0 * de, 2.0)
    log.info("static equilibrium: %d Newton iterations", total)
    return q
