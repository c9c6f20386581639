"""One compiled call per Newton iterate of a transient FE run.

The generalized-α solver evaluates, at each Newton iterate x (the step increment), the Newmark
kinematics (a, v, q from x), the model's forces g and inertia M a, and the balance
R = (1 − α_m) M a + α_m M a_n + (1 − α_f) g + α_f g_n with its norms. In Python these are
five calls and a dozen temporaries per iterate; :func:`balance_kernel` does all of it in one
compiled call (on the Jinqian string a run is 5–8 % faster for it), including the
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
from ..fem.kernels import dynamic_forces
from .bitrock import LAW_PI_TOP_DRIVE, LAW_RATE_INDEPENDENT_BIT, rate_independent_law

_N_PAR = 9   # parameters per point law (the longest: the rate-independent bit)


@njit(cache=True)
def _point_laws(kind, dofs, par, qf, vf, f):
    """f −= the laws' forces on the string at their (full) DOFs; a DOF < 0 is unused."""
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
        if i >= 0:
            f[i] -= f0
        if j >= 0:
            f[j] -= f1


@njit(cache=True)
def balance_kernel(x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf, free, pdof, pq, pv, pa,
                   kind, dofs, par, Mfp, grav, loads, Pfix, geo, ray_a, ray_b, Tb, dmis, EAL, rp, col, ev,
                   grp, gcol, gv, cidx, cpar, me, ub, dcoef, sdof, sk, bnode, bM, bG, cplane, cbars, cG):
    """Kinematics, residual with point laws, and balance at the increment x (module docstring).

    The same equations as :func:`~drillstring.integrators.generalized_alpha.kinematics`,
    :func:`~drillstring.fem.kernels.residual_kernel` and
    :func:`~drillstring.integrators.generalized_alpha.balance` in sequence, with the Newmark
    update fused into the expansion to full vectors and the reduction fused into the balance
    (two sweeps over the unknowns instead of eight). Returns ``red`` (6,n): the rows R, g, a, v,
    q, M a (the integrator's), ‖R‖, R_ref, ``full`` (3,nf): the rows q, v, a of all DOFs, the
    contact forces (nc,4) and normal forces (nc,). Stacked rows: every array handed back to
    Python costs its boxing, as much as a sweep over it.
    """
    nf = grav.shape[0]
    n = free.shape[0]
    red = np.empty((6, n))
    full = np.zeros((3, nf))
    R, g, a, v, q, Ma = red[0], red[1], red[2], red[3], red[4], red[5]
    qf, vf, af = full[0], full[1], full[2]
    for k in range(n):      # a = (x − c0)/(β h²), v = ṽ + γ h a, q = q_n + x
        ak = (x[k] - c0[k]) / bh2
        vk = v_tilde[k] + gh * ak
        qk = q_n[k] + x[k]
        a[k] = ak
        v[k] = vk
        q[k] = qk
        i = free[k]
        qf[i] = qk
        vf[i] = vk
        af[i] = ak
    for p in range(pdof.shape[0]):
        qf[pdof[p]] = pq[p]
        vf[pdof[p]] = pv[p]
    f, fm, _, fc, Fn = dynamic_forces(qf, vf, af, geo, Pfix, Tb, dmis, EAL, rp, col, ev, grp, gcol, gv, cidx, cpar,
                                      me, ub, dcoef, sdof, sk, bnode, bM, bG, cplane, cbars, cG, ray_a, ray_b)
    _point_laws(kind, dofs, par, qf, vf, f)
    for p in range(pdof.shape[0]):      # after the passes: their inertia comes through M_fp a_p
        af[pdof[p]] = pa[p]
    inertia = np.empty(n)
    forces = np.empty(n)
    for k in range(n):      # g, M a and R = cm M a + α_m M a_n + cf g + α_f g_n
        i = free[k]
        gk = f[i] - grav[i] - loads[i]
        mk = fm[i]
        g[k] = gk
        Ma[k] = mk
        inertia[k] = cm * mk + Ma_n[k]
        forces[k] = cf * gk + f_n[k]
    for p in range(pdof.shape[0]):
        if pa[p] != 0.0:    # the mass coupling of an accelerating prescribed DOF
            for k in range(n):
                g[k] += Mfp[p, k] * pa[p]
                forces[k] += cf * Mfp[p, k] * pa[p]
    for k in range(n):
        R[k] = inertia[k] + forces[k]
    si, sf, sr = _sums_of_squares(inertia, forces, R)
    nR = np.sqrt(sr) if np.isfinite(sr) else np.inf
    return red, nR, np.sqrt(max(si, sf)), full, fc, Fn


@njit(cache=True, fastmath={"reassoc", "contract"})
def _sums_of_squares(a, b, c):
    """Σa², Σb², Σc² (reassociated: the three sums vectorize; NaN and inf still propagate)."""
    sa = 0.0
    sb = 0.0
    sc = 0.0
    for k in range(a.shape[0]):
        sa += a[k] * a[k]
        sb += b[k] * b[k]
        sc += c[k] * c[k]
    return sa, sb, sc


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
            x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf, self.free, self.pdof, pq, pv, pa,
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
