"""The string inside the moving riser: the wall seam, the moving-wall contact, the coupled step.

**The wall seam.** A wall is ``wall(t, md) -> (offset (n, 2), velocity (n, 2))``: the lateral
position and velocity (m, m/s, in the node frame's (h, r) = (north, east) of a vertical hole)
of the wall's axis at time t and measured depths md. A fixed hole is the wall with zero offset;
the riser's wall is its FE displacement, interpolated linearly along MD between riser nodes
and linearly in time between the riser's states at the ends of the step (:class:`RiserWall`).

**One contact law.** The wall law of :mod:`drillstring.fem.contact` (seed 002 eqs. 1–6: normal
force from the penetration and its rate, friction opposing the sliding velocity, Stribeck) is
written in the string's position relative to the wall's axis. :class:`MovingWallContact` calls
that same compiled kernel, ``contact_kernel``, with the relative state x − o(t), ẋ − ȯ(t): the
penetration, its rate and the sliding velocity (hence the friction direction) are then those
relative to the moving wall, and since o does not depend on the string's state its Jacobians
are the kernel's own. Its parameters are the FE model's own contact parameters at those nodes
(clearance, stiffness, damping from the restitution, μ, μ_s, v_reg, δ_s), so at zero wall
offset it gives the fixed-wall model's forces to the bit (tested).

**The coupled step** (:class:`CoupledSolver`): the string and the riser are stepped by their
own generalized-α solvers and iterated within each step (block Gauss–Seidel) until the
riser's displacement at the end of the step changes by less than ``tol`` between iterations:
riser step with the string's contact reaction (linear in time over the step), string step in
the riser's wall, the reaction from the string's new state, again. The iterations and the last
change are kept per step (the convergence measured, not assumed). From the second pass on the
interface force is relaxed by Aitken's factor: plain Gauss–Seidel once stalled at 2.7e-6 m
after 30 passes (12 t, 60 rpm, t = 6.21 s); relaxed, that run converges in at most 3 passes.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ..errors import CaseError, ConvergenceError
from ..fem.contact import contact_kernel
from ..integrators.base import IntegratorState, StepStatus

log = logging.getLogger(__name__)


def interpolation_matrix(md_from: np.ndarray, md_to: np.ndarray) -> np.ndarray:
    """W (n_to, n_from): linear interpolation along MD, so that y(md_to) = W @ y(md_from).

    Its transpose spreads point forces at md_to onto the md_from nodes with the same weights
    (the work-conjugate transfer: Σ f·(W d) = Σ (Wᵀ f)·d).
    """
    md_from = np.asarray(md_from, float)
    W = np.zeros((np.size(md_to), md_from.size))
    for i, s in enumerate(np.atleast_1d(md_to)):
        j = int(np.clip(np.searchsorted(md_from, s) - 1, 0, md_from.size - 2))
        a = (s - md_from[j]) / (md_from[j + 1] - md_from[j])
        a = min(max(a, 0.0), 1.0)
        W[i, j] += 1.0 - a
        W[i, j + 1] += a
    return W


class FixedWall:
    """The wall of a fixed hole: offset and velocity zero everywhere."""

    def __call__(self, t, md):
        n = np.size(md)
        return np.zeros((n, 2)), np.zeros((n, 2))


@dataclass
class RiserWall:
    """The riser's bore as a wall: its lateral displacement between two states of a step.

    ``md`` (nr,): riser node MDs; ``set_interval`` gives the states (t0, d0, v0) and (t1, d1, v1),
    d and v (nr, 2) in (north, east). For t outside [t0, t1] the nearer end is used.
    """

    md: np.ndarray
    t0: float = 0.0
    t1: float = 0.0
    d0: np.ndarray = None
    v0: np.ndarray = None
    d1: np.ndarray = None
    v1: np.ndarray = None

    def __post_init__(self):
        nr = np.size(self.md)
        for name in ("d0", "v0", "d1", "v1"):
            if getattr(self, name) is None:
                setattr(self, name, np.zeros((nr, 2)))
        self._cache = {}

    def set_interval(self, t0, d0, v0, t1, d1, v1):
        self.t0, self.t1 = float(t0), float(t1)
        self.d0, self.v0, self.d1, self.v1 = d0, v0, d1, v1

    def weights(self, md) -> np.ndarray:
        key = np.asarray(md, float).tobytes()
        W = self._cache.get(key)
        if W is None:
            W = self._cache[key] = interpolation_matrix(self.md, md)
        return W

    def state(self, t):
        """Riser lateral displacement and velocity (nr, 2) at time t (linear between the step's ends)."""
        span = self.t1 - self.t0
        s = 1.0 if span <= 0 else min(max((t - self.t0) / span, 0.0), 1.0)
        return (1.0 - s) * self.d0 + s * self.d1, (1.0 - s) * self.v0 + s * self.v1

    def __call__(self, t, md):
        d, v = self.state(t)
        W = self.weights(md)
        return W @ d, W @ v


class MovingWallContact:
    """Wall contact at ``nodes`` of a string against a moving ``wall`` (an extra term of its FEModel).

    ``params`` (nc, 9): the contact kernel's per-node parameters (clearance, radius, k, c_d, μ,
    v_reg, δ_s, μ_s, v_s) — the model's own (:func:`contact_params`).
    """

    def __init__(self, nodes, node_md, params, wall):
        self.nodes = np.asarray(nodes, np.int64)
        self.md = np.asarray(node_md, float)
        self.params = [np.ascontiguousarray(params[:, j]) for j in range(params.shape[1])]
        self.wall = wall
        self.dofs = (6 * self.nodes[:, None] + np.arange(4)[None, :]).ravel()
        self.last = None

    def relative(self, t, q_full, v_full):
        """String (u, v, w, θx) and rates at the nodes relative to the wall's axis: (nc, 4) each."""
        x = q_full.reshape(-1, 6)[self.nodes, :4].copy()
        xd = v_full.reshape(-1, 6)[self.nodes, :4].copy()
        o, od = self.wall(t, self.md)
        x[:, 1:3] -= o
        xd[:, 1:3] -= od
        return x, xd

    def forces(self, t, q_full, v_full):
        """f (nc, 4) on the string (axial friction, lateral force, friction torque), Jq, Jv, F_n (nc,)."""
        x, xd = self.relative(t, q_full, v_full)
        f, Jq, Jv, Fn = contact_kernel(x, xd, *self.params)
        self.last = (t, f, Fn)
        return f, Jq, Jv, Fn

    def force_entries(self, t, q_full, v_full):
        f = self.forces(t, q_full, v_full)[0]
        return self.dofs, f.ravel()

    def evaluate(self, t, q_full, v_full):
        f, Jq, Jv, _ = self.forces(t, q_full, v_full)
        n = q_full.size
        fx = np.zeros(n)
        fx[self.dofs] = f.ravel()
        r = np.repeat(self.dofs.reshape(-1, 4), 4, axis=1).ravel()
        c = np.tile(self.dofs.reshape(-1, 4), (1, 4)).ravel()
        K = sp.csr_matrix((Jq.ravel(), (r, c)), shape=(n, n))
        C = sp.csr_matrix((Jv.ravel(), (r, c)), shape=(n, n))
        return fx, K, C


def contact_params(model, nodes) -> np.ndarray:
    """The FE model's contact-kernel parameters (nc, 9) at ``nodes`` (all must be contact nodes)."""
    pos = {int(n): k for k, n in enumerate(model.contact_nodes)}
    missing = [int(n) for n in nodes if int(n) not in pos]
    if missing:
        raise CaseError("riser", f"nodes {missing[:3]}", "string nodes inside the riser checked for contact")
    return np.ascontiguousarray(model._cpar[[pos[int(n)] for n in nodes]])   # the model's own law parameters


@dataclass
class ContactReaction:
    """The string's contact force on the riser nodes (nr, 2), linear in time between F0 at t0 and
    F1 at t1 (an extra term of the riser's FEModel: force entries only, no Jacobian)."""

    n_nodes: int
    t0: float = 0.0
    t1: float = 0.0
    F0: np.ndarray = None
    F1: np.ndarray = None

    def __post_init__(self):
        self.F0 = np.zeros((self.n_nodes, 2)) if self.F0 is None else self.F0
        self.F1 = self.F0.copy() if self.F1 is None else self.F1
        nodes = np.arange(self.n_nodes)
        self.dofs = np.concatenate([6 * nodes + 1, 6 * nodes + 2])

    def set(self, t0, F0, t1, F1):
        self.t0, self.t1, self.F0, self.F1 = float(t0), float(t1), F0, F1

    def at(self, t):
        span = self.t1 - self.t0
        s = 1.0 if span <= 0 else min(max((t - self.t0) / span, 0.0), 1.0)
        return (1.0 - s) * self.F0 + s * self.F1

    def force_entries(self, t, q_full, v_full):
        F = self.at(t)
        return self.dofs, np.concatenate([F[:, 0], F[:, 1]])

    def evaluate(self, t, q_full, v_full):
        fx = np.zeros(q_full.size)
        d, v = self.force_entries(t, q_full, v_full)
        fx[d] = v
        return fx, None, None


@dataclass
class CoupledSolver:
    """String and riser stepped together, iterated within each step (module docstring).

    ``string``: the run's own solver; ``riser_solver`` / ``riser_problem``: the riser's;
    ``contact`` the string's :class:`MovingWallContact`, ``reaction`` the riser's
    :class:`ContactReaction`; ``W`` (nc, nr) the string-node/riser-node interpolation.
    ``tol`` (m): the iteration stops when the riser's end-of-step displacement changes by less.
    """

    string: object
    riser_solver: object
    riser_problem: object
    riser_state: IntegratorState
    contact: MovingWallContact
    reaction: ContactReaction
    W: np.ndarray
    tol: float = 1e-6
    max_iter: int = 30
    iterations: list = field(default_factory=list)
    changes: list = field(default_factory=list)

    def _riser_lateral(self, s: IntegratorState):
        qf, vf, _ = self.riser_problem.model.expand(s.q, s.t, s.v)
        return qf.reshape(-1, 6)[:, 1:3].copy(), vf.reshape(-1, 6)[:, 1:3].copy()

    def reaction_of(self, t, q_full, v_full) -> np.ndarray:
        """Force of the string on the riser nodes (nr, 2): minus the wall's force on the string, spread by Wᵀ."""
        f = self.contact.forces(t, q_full, v_full)[0]
        return -(self.W.T @ f[:, 1:3])

    def init(self, problem, t0, q0, v0):
        d, v = self._riser_lateral(self.riser_state)
        self.contact.wall.set_interval(t0, d, v, t0, d, v)
        state = self.string.init(problem, t0, q0, v0)
        qf, vf, _ = problem.model.expand(state.q, state.t, state.v)
        F = self.reaction_of(t0, qf, vf)
        self.reaction.set(t0, F, t0, F)
        return state

    def step(self, problem, state, dt):
        t0, t1 = state.t, state.t + dt
        d0, v0 = self._riser_lateral(self.riser_state)
        F0 = self.reaction.at(t0)
        F1 = F0.copy()
        d_prev = r_prev = None
        omega = 1.0
        n_iter = n_rej = n_fac = 0
        for it in range(1, self.max_iter + 1):
            self.reaction.set(t0, F0, t1, F1)
            rs, st_r = self.riser_solver.step(self.riser_problem, self.riser_state, dt)
            d1, v1 = self._riser_lateral(rs)
            self.contact.wall.set_interval(t0, d0, v0, t1, d1, v1)
            ss, st_s = self.string.step(problem, state, dt)
            n_iter += st_s.n_iter
            n_rej += st_s.n_rejected
            n_fac += st_s.n_factorizations
            qf, vf, _ = problem.model.expand(ss.q, ss.t, ss.v)
            F_new = self.reaction_of(t1, qf, vf)
            change = np.inf if d_prev is None else float(np.max(np.abs(d1 - d_prev)))
            d_prev = d1
            # a step without contact at either end needs no second pass
            if change <= self.tol or (it == 1 and not np.any(F0) and not np.any(F_new)):
                F1 = F_new
                break
            # Aitken's relaxation of the interface force (Irons & Tuck): plain Gauss-Seidel (ω = 1)
            # can stall just above the tolerance when a stiff contact flips between passes
            r = F_new - F1
            if r_prev is not None:
                dr = r - r_prev
                den = float(np.sum(dr * dr))
                if den > 0.0:
                    omega = min(max(-omega * float(np.sum(r_prev * dr)) / den, 0.05), 1.0)
            F1 = F1 + omega * r
            r_prev = r
        else:
            raise ConvergenceError(f"riser-string coupling: no convergence at t = {t1:.6g} s after {self.max_iter} "
                                   f"iterations (last change of the riser displacement {change:.3g} m)")
        self.reaction.set(t0, F0, t1, F1)
        self.riser_state = rs
        self.iterations.append(it)
        self.changes.append(0.0 if not np.isfinite(change) else change)
        return ss, StepStatus(st_s.n_substeps, n_rej, n_iter, n_fac, st_s.h_min)


__all__ = ["ContactReaction", "CoupledSolver", "FixedWall", "MovingWallContact", "RiserWall", "contact_params",
           "interpolation_matrix"]
