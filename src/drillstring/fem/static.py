"""Static equilibrium with wall contact: Newton with line search and load stepping.

Solves r(q; λ) = f_int(q) − λ f_ext − f_contact(q, v_kin) = 0 for λ → 1. The friction direction
comes from an imposed kinematic velocity v_kin (tripping speed on u, surface rotation on θx),
so one solver gives the stiff-string hook loads tripping in and out and rotating, and the
surface torque.

Start: a penalty contact problem started on the hole axis would see an unsupported string
(a 1 km horizontal pipe "deflects" kilometres in the first linear step), so the first guess
already lies on the wall where a soft-string estimate says it presses: the lateral load
w_lat + T κ (gravity across the hole plus the tension pulling the string to the inside of
the bends), with T from the weight below. Newton then corrects it (from a given start first,
e.g. a neighbouring load case, then from the guess). If both fail the load is applied in
increments from the guess (λ ramps the loads and the pre-bend, not the guess).
"""
from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import scipy.sparse.linalg as spla

from ..errors import CaseError, ConvergenceError
from .model import FEModel

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class StaticOptions:
    """Newton controls: tolerances on the residual (N) relative to the load scale and on the step."""

    tol: float = 1e-8            # ‖r‖∞ ≤ tol·(‖f_ext‖∞ + ‖f_prebend‖∞)
    max_iter: int = 250
    max_cuts: int = 8
    line_search: int = 10        # halvings of the step at most
    initial_guess: bool = True

    def __post_init__(self):
        if not self.tol > 0:
            raise CaseError("static.tol", self.tol, "> 0")
        if self.max_iter < 1:
            raise CaseError("static.max_iter", self.max_iter, ">= 1")


@dataclass(frozen=True)
class StaticState:
    """Equilibrium: free DOFs q, full q, the kinematic velocity used, reactions (full), iterations."""

    q: np.ndarray
    q_full: np.ndarray
    v_kin: np.ndarray
    reactions: np.ndarray
    iterations: int
    residual_norm: float


def kinematic_velocity(model: FEModel, axial_speed=0.0, spin=0.0):
    """Full velocity vector for the friction direction: u̇ = axial_speed (m/s, + down-hole), θ̇x = spin (rad/s)."""
    v = np.zeros(model.n_nodes * 6)
    v[0::6] = axial_speed
    v[3::6] = spin
    return v


def initial_guess(model: FEModel):
    """Lateral offsets at the wall, towards the soft-string side load (full vector)."""
    q = np.zeros(model.n_nodes * 6)
    if model.contact is None:
        return q
    F = model.node_frames
    g = model.gravity_full.reshape(-1, 6)
    loads = model.loads_full.reshape(-1, 6)
    # tension carried at each node ≈ axial load below it (top held, bit end loaded)
    ax = g[:, 0] + loads[:, 0]
    T = np.concatenate([np.cumsum(ax[::-1])[::-1][1:], [0.0]])
    T = np.maximum(T, 0.0)   # compression pushes nowhere in particular at this level
    t = F[:, 0]
    dt = np.gradient(t, model.node_md, axis=0)                 # κ n (1/m), global
    kap_h = np.einsum("ni,ni->n", dt, F[:, 1])
    kap_r = np.einsum("ni,ni->n", dt, F[:, 2])
    trib = model.node_trib
    lat = g[:, 1:3] / np.maximum(trib, 1e-12)[:, None]        # gravity across the hole (N/m)
    lat = lat + T[:, None] * np.stack([kap_h, kap_r], axis=1)
    mag = np.linalg.norm(lat, axis=1)
    c = np.zeros(model.n_nodes)
    k = np.ones(model.n_nodes)
    c[model.contact_nodes] = model.contact_clearance
    k[model.contact_nodes] = model.contact_stiffness
    ok = mag > 1e-9
    off = np.zeros((model.n_nodes, 2))
    pen = mag * trib / k
    off[ok] = lat[ok] / mag[ok, None] * (c[ok] + pen[ok])[:, None]
    q.reshape(-1, 6)[:, 1:3] = off
    q[~model.free] = 0.0
    return q


def _norm(x):
    return float(np.max(np.abs(x))) if x.size else 0.0


def solve_static(model: FEModel, v_kin=None, q0=None, options: StaticOptions = StaticOptions()) -> StaticState:
    """Static equilibrium of ``model`` (see module docstring). Raises ConvergenceError."""
    v_kin = np.zeros(model.n_nodes * 6) if v_kin is None else np.asarray(v_kin, float)
    qg = initial_guess(model) if options.initial_guess else np.zeros(model.n_nodes * 6)
    qg = qg[model.free]
    scale = _norm(model.gravity_full + model.loads_full) + _norm(model.f0) + 1.0
    tol = options.tol * scale
    total = 0
    # the full load first, from the given start and then from the soft-string guess
    for start in ([] if q0 is None else [np.asarray(q0, float)]) + [qg]:
        ok, q_new, it, rn = _newton(model, start.copy(), v_kin, 1.0, tol, options)
        total += it
        if ok:
            log.info("static: converged in %d iterations (‖r‖ = %.3g N)", it, rn)
            break
    q_conv = q_new if ok else qg.copy()
    lam = 1.0 if ok else 0.0
    dlam = 0.5
    cuts = 0
    # otherwise ramp the loads (and the pre-bend) from the guess, cutting the increment on failure
    while lam < 1.0:
        target = min(1.0, lam + dlam)
        ok, q_new, it, rn = _newton(model, q_conv.copy(), v_kin, target, tol, options)
        total += it
        if ok:
            lam, q_conv = target, q_new
            log.info("static: λ = %.3f converged in %d iterations (‖r‖ = %.3g N)", lam, it, rn)
            dlam = min(2 * dlam, 1.0 - lam) if lam < 1.0 else dlam
        else:
            cuts += 1
            if cuts > options.max_cuts:
                raise ConvergenceError(
                    f"static equilibrium: no convergence at load factor {target:.4f} after {cuts} cuts "
                    f"(‖r‖ = {rn:.3g} N, tolerance {tol:.3g} N)")
            dlam /= 2.0
            log.info("static: cutting the load step to %.4f", dlam)
    q = q_conv
    qf, _, _ = model.expand(q, 0.0)
    rfull = _full_static_residual(model, qf, v_kin, 1.0)
    reactions = np.where(model.free, 0.0, rfull)
    return StaticState(q, qf, v_kin, reactions, total, _norm(rfull[model.free]))


def _full_static_residual(model, qf, v_kin, lam):
    fint, _, _ = model.internal_force(qf, scale=lam)
    return fint - lam * (model.gravity_full + model.loads_full) - model.contact_force(qf, v_kin)[0]


def _lateral_index(model):
    """Reduced indices of the lateral DOFs (v, w) of contact nodes and their clearances."""
    red = model.asm.reduced_index
    if model.contact is None:
        return np.zeros(0, int), np.zeros(0)
    idx, c = [], []
    for k in (1, 2):
        r = red[model.contact_nodes * 6 + k]
        ok = r >= 0
        idx.append(r[ok]); c.append(model.contact_clearance[ok])
    return np.concatenate(idx), np.concatenate(c)


def _newton(model, q, v_kin, lam, tol, opt):
    r = model.static_residual(q, v_kin, lam)
    rn = _norm(r)
    lat, clr = _lateral_index(model)
    # a Newton step may not move a node across more than half its clearance: the contact is a
    # stiff penalty and a linear prediction far beyond the next contact state is meaningless
    cap = 0.5 * np.maximum(clr, 1e-3)
    for it in range(1, opt.max_iter + 1):
        if rn <= tol:
            return True, q, it - 1, rn
        K = model.static_tangent(q, v_kin, lam).tocsc()
        try:
            dq = spla.splu(K).solve(-r)
        except RuntimeError:   # singular tangent: an unsupported string (buckled, lost contact)
            return False, q, it, rn
        # backtracking line search on ‖r‖₂ (Armijo-like decrease), from the capped step
        a = 1.0
        if lat.size:
            a = min(1.0, float(np.min(cap / np.maximum(np.abs(dq[lat]), 1e-300))))
        r2 = float(r @ r)
        for _ in range(opt.line_search):
            qt = q + a * dq
            rt = model.static_residual(qt, v_kin, lam)
            if float(rt @ rt) <= (1.0 - 1e-4 * a) * r2:
                break
            a *= 0.5
        q, r = qt, rt
        rn = _norm(r)
    return rn <= tol, q, opt.max_iter, rn
