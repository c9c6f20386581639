"""One compiled call per Newton iterate of a transient FE run.

The generalized-α solver evaluates, at each Newton iterate x (the step increment), the Newmark
kinematics (a, v, q from x), the model's forces g and inertia M a, and the balance
R = (1 − α_m) M a + α_m M a_n + (1 − α_f) g + α_f g_n with its norms. In Python these are
five calls and a dozen temporaries per iterate; :func:`balance_kernel` does all of it in one
compiled call (on the Jinqian string a run is about 5 % faster for it), including the
bit–rock law and the top drive, which enter as compiled point laws (:func:`_point_laws`) with
their time-dependent parameters (rock surface at ROP·t, speed set point) fixed per call.

:func:`fused_balance` returns the hook for :class:`~drillstring.transient.problem.FEProblem`
(``balance``, see :mod:`drillstring.integrators.generalized_alpha`) or None where the model has
what the kernel does not cover: a bent housing (its prebend turns with the spin) or an extra
term without ``compiled_law`` (the RGD bit with its history). Those runs take the general path,
with the same equations; the tests check that both paths give the same iterates and the same
steps (tests/fem/test_fast_kernels.py).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from ..controls import pi_torque
from ..fem.kernels import dynamic_forces, expand_free, reduce_forces
from ..integrators.generalized_alpha import balance, kinematics
from .bitrock import LAW_PI_TOP_DRIVE, LAW_RATE_INDEPENDENT_BIT, rate_independent_law

_N_PAR = 9   # parameters per point law (the longest: the rate-independent bit)


@njit(cache=True)
def _point_laws(kind, dofs, par, qf, vf, red, r):
    """r −= the laws' forces on the string at their DOFs (reduced; DOFs < 0 or fixed skipped),
    as the general path takes an extra term's ``force_entries``."""
    for m in range(kind.shape[0]):
        p = par[m]
        i, j = dofs[m, 0], dofs[m, 1]
        f0 = 0.0
        f1 = 0.0
        if kind[m] == LAW_RATE_INDEPENDENT_BIT:     # −W on u, −T on θx of the bit
            W, T, _, _, _, _, _ = rate_independent_law(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8],
                                                       qf[i], vf[i], vf[j])
            f0, f1 = -W, -T
        elif kind[m] == LAW_PI_TOP_DRIVE:           # motor torque on θx of the top
            f0 = pi_torque(p[0], p[1], vf[i], qf[i], p[2], p[3], p[4], p[5])[0]
        if i >= 0 and red[i] >= 0:
            r[red[i]] -= f0
        if j >= 0 and red[j] >= 0:
            r[red[j]] -= f1


@njit(cache=True)
def balance_kernel(x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf, free, pdof, pq, pv, pa, red_idx,
                   kind, dofs, par, Mfp, grav, loads, Pfix, geo, ray_a, ray_b, Tb, dmis, EAL, rp, col, ev,
                   grp, gcol, gv, cidx, cpar, me, ub, dcoef, sdof, sk, bnode, bM, bG, cplane, cbars, cG):
    """Kinematics, residual with point laws, and balance at the increment x (module docstring).

    :func:`~drillstring.integrators.generalized_alpha.kinematics`, the residual of
    :func:`~drillstring.fem.kernels.residual_kernel` (the same helpers) with the point laws, and
    :func:`~drillstring.integrators.generalized_alpha.balance`, in one call. Returns ``red``
    (6,n): the rows R, g, a, v, q, M a (the integrator's), ‖R‖, R_ref, ``full`` (3,nf): the rows
    q, v, a of all DOFs, the contact forces (nc,4) and normal forces (nc,). Stacked rows: every
    array handed back to Python costs its boxing, as much as a sweep over it.
    """
    n = free.shape[0]
    red = np.empty((6, n))
    full = np.zeros((3, grav.shape[0]))
    a, v, q = kinematics(x, c0, q_n, v_tilde, bh2, gh)
    qf, vf, af = full[0], full[1], full[2]
    expand_free(q, v, a, free, pdof, pq, pv, qf, vf, af)
    f, fm, _, fc, Fn = dynamic_forces(qf, vf, af, geo, Pfix, Tb, dmis, EAL, rp, col, ev, grp, gcol, gv, cidx, cpar,
                                      me, ub, dcoef, sdof, sk, bnode, bM, bG, cplane, cbars, cG, ray_a, ray_b)
    g, Ma = red[1], red[5]
    reduce_forces(f, fm, grav, loads, Mfp, pa, free, g, Ma)
    _point_laws(kind, dofs, par, qf, vf, red_idx, g)
    for p in range(pdof.shape[0]):      # after the passes: the observer's full a has a_p too
        af[pdof[p]] = pa[p]
    R, nR, ref = balance(Ma, Ma_n, g, f_n, cm, cf)
    red[0, :] = R
    red[2, :] = a
    red[3, :] = v
    red[4, :] = q
    return red, nR, ref, full, fc, Fn


class _FusedBalance:
    """The ``balance`` hook of one model: prescribed motions and point laws are set up once
    per time t (all the iterates of a step share it), then each call is one kernel call.

    The laws' parameters are read from the terms when t changes: a term whose parameters are
    changed by hand between two calls at the same t is seen at the next t only (the laws here
    depend on t and their constants alone)."""

    def __init__(self, model, terms):
        self.model = model
        self.terms = terms
        self.free = np.nonzero(model.free)[0].astype(np.int64)
        self.red = np.ascontiguousarray(model.asm.reduced_index, dtype=np.int64)
        self.pdof = np.array([p.dof for p in model.prescribed], dtype=np.int64)
        n = len(terms)
        self.kind = np.zeros(n, dtype=np.int64)
        self.dofs = -np.ones((n, 2), dtype=np.int64)
        self.par = np.zeros((n, _N_PAR))
        self._t = None
        self._pres = None
        self.last = None        # (q, v, full q, full v, full a) of the last call

    def _at(self, t):
        if t != self._t:
            for m, term in enumerate(self.terms):
                kind, dofs, par = term.compiled_law(t)
                self.kind[m] = kind
                self.dofs[m, :len(dofs)] = dofs
                self.par[m, :len(par)] = par
            self._pres = self.model.prescribed_at(t)
            self._t = t
        return self._pres

    def __call__(self, t, x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf):
        pq, pv, pa = self._at(t)
        red, nR, ref, full, fc, Fn = balance_kernel(
            x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf, self.free, self.pdof, pq, pv, pa, self.red,
            self.kind, self.dofs, self.par, *self.model.kernel_args)
        R, g, a, v, q, Ma = red
        qf, vf, af = full
        self.model.note_contact(qf, vf, fc, Fn)
        self.last = (q, v, qf, vf, af)
        return R, nR, ref, g, a, v, q, Ma


_KNOWN_LAWS = (LAW_RATE_INDEPENDENT_BIT, LAW_PI_TOP_DRIVE)


def fused_balance(model):
    """The compiled ``balance`` hook for ``model`` (an FEModel), or None (module docstring):
    also None for a term whose ``compiled_law`` names a kind :func:`_point_laws` does not know."""
    if model.bends or not all(hasattr(term, "compiled_law") for term in model.extra_terms):
        return None
    if any(term.compiled_law(0.0)[0] not in _KNOWN_LAWS for term in model.extra_terms):
        return None
    return _FusedBalance(model, list(model.extra_terms))


__all__ = ["balance_kernel", "fused_balance"]
