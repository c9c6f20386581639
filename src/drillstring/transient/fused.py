"""One compiled call per Newton iterate of a transient FE run, and many steps per compiled call.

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

:func:`run_steps` goes one level up (issue 16): up to a batch of whole steps in one compiled
call — predictor, the modified-Newton iterations with the kept factorization, the
refactorizations where the solver refactorizes (and the first factorization of a state without
one), the convergence and acceptance tests, the terms' values, the accepted states written into
preallocated buffers — and returns to Python only where the solver's own step must act (a line
search after a fresh tangent, a rejection or substep, a sparse factorization, a state the run
does not accept) or at the batch's end (checkpoint, run end, max_steps). It repeats the
Python step's arithmetic operation for operation (the same compiled helpers in the same order),
so a batched run equals the unbatched one bit for bit (tests/transient/test_batch_steps.py).
:class:`BatchStepper` drives it for :func:`~drillstring.transient.run.run_transient`.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from ..controls import pi_torque
from ..fem.kernels import _copy_run, expand_free, forces_workspace, reduced_forces_into
from ..fem.tangent import tangent_kernel
from ..integrators.generalized_alpha import _predict_into, _update_into, balance_into, kinematics_into
from ..integrators.linalg import _MAX_GROWTH, Factorization, _bt_factor6, _bt_solve6
from .bitrock import LAW_PI_TOP_DRIVE, LAW_RATE_INDEPENDENT_BIT, rate_independent_law
from .resume import _worst_excess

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
                   kind, dofs, par, md, ws):
    """Kinematics, residual with point laws, and balance at the increment x (module docstring).

    :func:`~drillstring.integrators.generalized_alpha.kinematics`, the residual of
    :func:`~drillstring.fem.kernels.residual_kernel` of the model ``md`` (its
    :class:`~drillstring.fem.kernels.ResidualData`; the same helpers) with the point laws, and
    :func:`~drillstring.integrators.generalized_alpha.balance`, in one call. Returns ``red``
    (6,n): the rows R, g, a, v, q, M a (the integrator's), ‖R‖, R_ref, ``full`` (3,nf): the rows
    q, v, a of all DOFs, the contact forces (nc,4) and normal forces (nc,). Stacked rows: every
    array handed back to Python costs its boxing, as much as a sweep over it. ``ws``: the forces'
    scratch and index maps (:func:`~drillstring.fem.kernels.forces_workspace`, with inertia),
    kept by the caller from call to call.
    """
    n = free.shape[0]
    nf = md.grav.shape[0]
    red = np.empty((6, n))             # written in place: no temporaries, no row copies
    full = np.empty((3, nf))           # every entry set by expand_free (fixed DOFs 0)
    fc = np.empty((md.cidx.shape[0], 4))
    Fn = np.empty(md.cidx.shape[0])
    nR, ref = _balance_into(x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf, pdof, pq, pv, pa, red_idx, kind, dofs,
                            par, md, red, full, fc, Fn, ws)
    return red, nR, ref, full, fc, Fn


@njit(cache=True)
def _balance_into(x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf, pdof, pq, pv, pa, red_idx, kind, dofs, par, md,
                  red, full, fc, Fn, ws):
    """:func:`balance_kernel` into the caller's arrays: red (6,n), full (3,nf), fc (nc,4), Fn
    (nc,) (all overwritten), ws the forces' scratch (:func:`~drillstring.fem.kernels.forces_workspace`,
    with inertia). Returns ‖R‖, R_ref."""
    R, g, a, v, q, Ma = red[0], red[1], red[2], red[3], red[4], red[5]
    kinematics_into(x, c0, q_n, v_tilde, bh2, gh, a, v, q)
    qf, vf, af = full[0], full[1], full[2]
    expand_free(q, v, a, md.runs, pdof, pq, pv, qf, vf, af)
    reduced_forces_into(qf, vf, af, md, pa, g, Ma, fc, Fn, ws)
    _point_laws(kind, dofs, par, qf, vf, red_idx, g)
    for p in range(pdof.shape[0]):      # after the passes: the observer's full a has a_p too
        af[pdof[p]] = pa[p]
    return balance_into(Ma, Ma_n, g, f_n, cm, cf, R)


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
        self._ws = None         # (the model's ResidualData, its forces_workspace): one per model data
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
        md = self.model.kernel_args
        if self._ws is None or self._ws[0] is not md:     # scratch and index maps, made once (not per call)
            self._ws = (md, forces_workspace(md, md.grav.shape[0], True))
        red, nR, ref, full, fc, Fn = balance_kernel(
            x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf, self.free, self.pdof, pq, pv, pa, self.red,
            self.kind, self.dofs, self.par, md, self._ws[1])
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





# ---- many steps in one compiled call ----------------------------------------------------------
#: why :func:`run_steps` returned: the batch is full, or the next step needs Python (a line
#: search, a rejection, a substep, a sparse factorization, a state the run does not accept)
BATCH_FULL, BATCH_NEEDS_PYTHON = 0, 1


@njit(cache=True)
def _dot(x):
    """x·x as numpy's ``x.dot(x)`` computes it (BLAS ddot), for the same convergence test."""
    return np.dot(x, x)


@njit(cache=True)
def _law_entries(kind, dofs, par, qf, vf, red_idx, cK, cC, D, L, U):
    """The point laws' Jacobians added to the node blocks as ``FEModel.iteration_matrix`` adds an
    extra term's (``evaluate``'s lazy K, C): −cK K_x − cC C_x on free DOFs, the entries of each
    law in the order its ``evaluate`` lists them, zeros of the bit dropped as it drops them.
    False where an entry couples nodes that are not neighbours (the model's sparse fallback)."""
    e_r = np.empty(10, np.int64)
    e_c = np.empty(10, np.int64)
    e_v = np.empty(10)
    n = 0
    for m in range(kind.shape[0]):
        p = par[m]
        i, j = dofs[m, 0], dofs[m, 1]
        if kind[m] == LAW_RATE_INDEPENDENT_BIT:     # K: (u,u) −∂W/∂u, (θ,u) −∂T/∂u; C: (u,u), (θ,u), (θ,θ)
            _, _, dWu, dWud, dTu, dTud, dTom = rate_independent_law(p[0], p[1], p[2], p[3], p[4], p[5], p[6],
                                                                    p[7], p[8], qf[i], vf[i], vf[j])
            if cK != 0.0:
                for r, c, val in ((i, i, -dWu), (j, i, -dTu)):
                    if val != 0.0 and red_idx[r] >= 0 and red_idx[c] >= 0:
                        e_r[n], e_c[n], e_v[n] = r, c, -cK * val
                        n += 1
            if cC != 0.0:
                for r, c, val in ((i, i, -dWud), (j, i, -dTud), (j, j, -dTom)):
                    if val != 0.0 and red_idx[r] >= 0 and red_idx[c] >= 0:
                        e_r[n], e_c[n], e_v[n] = r, c, -cC * val
                        n += 1
        elif kind[m] == LAW_PI_TOP_DRIVE:           # K: (θ,θ) ∂τ/∂φ, C: (θ,θ) ∂τ/∂ω (kept when zero)
            _, dth, dom = pi_torque(p[0], p[1], vf[i], qf[i], p[2], p[3], p[4], p[5])
            if red_idx[i] >= 0:
                if cK != 0.0:
                    e_r[n], e_c[n], e_v[n] = i, i, -cK * dth
                    n += 1
                if cC != 0.0:
                    e_r[n], e_c[n], e_v[n] = i, i, -cC * dom
                    n += 1
    for k in range(n):
        if abs(e_r[k] // 6 - e_c[k] // 6) > 1:
            return False
    for k in range(n):                 # np.add.at on D, then U, then L: one entry after the other
        if e_r[k] // 6 == e_c[k] // 6:
            D[e_r[k] // 6, e_r[k] % 6, e_c[k] % 6] += e_v[k]
    for k in range(n):
        if e_c[k] // 6 == e_r[k] // 6 + 1:
            U[e_r[k] // 6, e_r[k] % 6, e_c[k] % 6] += e_v[k]
    for k in range(n):
        if e_r[k] // 6 == e_c[k] // 6 + 1:
            L[e_c[k] // 6, e_r[k] % 6, e_c[k] % 6] += e_v[k]
    return True


@njit(cache=True)
def _all_finite(X):
    """Whether every entry of X (C-contiguous) is finite: the largest exponent field of its
    entries' bits is below inf/NaN's all-ones. An integer max over the whole array vectorizes;
    the early-exit loop over np.isfinite did not (41 of the 545 µs of a refactorization)."""
    b = X.reshape(X.size).view(np.int64)
    m = 0
    for i in range(b.shape[0]):
        m = max(m, b[i] & 0x7FF0000000000000)
    return m < 0x7FF0000000000000


@njit(cache=True)
def _refactor(qf, vf, tan, kind, dofs, par, red_idx, cK, cC):
    """The block factorization of the iteration matrix at (qf, vf), as the solver's ``factorize``
    builds it (``FEModel.iteration_matrix`` → ``linalg.Factorization``): the constant blocks
    cM M + cC C₀ + cK K₀, the state-dependent ones by ``tangent_kernel``, the point laws' entries,
    the 6×6 block LU. ok False where the Python path takes another way (non-finite blocks: its
    error; a pivot growth beyond ``_MAX_GROWTH`` or non-neighbour entries: a sparse LU)."""
    targs, nargs, fr, D0, L0, U0 = tan
    D, L, U = D0.copy(), L0.copy(), U0.copy()
    none = np.zeros(0)
    tangent_kernel(qf, vf, *targs, none, none, *nargs, True, fr, D, L, U, cK, cC)
    ok = _law_entries(kind, dofs, par, qf, vf, red_idx, cK, cC, D, L, U)
    if not (ok and _all_finite(D) and _all_finite(L) and _all_finite(U)):
        return D, L, U, False
    G, H, Pinv, growth = _bt_factor6(D, L, U)
    return G, H, Pinv, growth <= _MAX_GROWTH


@njit(cache=True)
def _terms_row(kind, dofs, par, qf, vf, out):
    """(top-drive torque, WOB, TOB) of the point laws at an accepted state: what the terms'
    ``force_entries`` leave in ``last`` there (``Observers.terms_now``; 0 without the term)."""
    out[0] = out[1] = out[2] = 0.0
    for m in range(kind.shape[0]):
        p = par[m]
        i, j = dofs[m, 0], dofs[m, 1]
        if kind[m] == LAW_RATE_INDEPENDENT_BIT:
            W, T, _, _, _, _, _ = rate_independent_law(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8],
                                                       qf[i], vf[i], vf[j])
            out[1], out[2] = W, T
        elif kind[m] == LAW_PI_TOP_DRIVE:
            out[0] = pi_torque(p[0], p[1], vf[i], qf[i], p[2], p[3], p[4], p[5])[0]


# nogil: a batch is ~40 ms of compiled code that touches no Python object; without the GIL the
# results writer's thread (output.py) writes its segments on the other core meanwhile.
@njit(cache=True, nogil=True)
def run_steps(q, v, a, g, Ma, a_prev, G, H, Pinv, index, fresh_start, ts, PQ, PV, PA, PAR, am, af, beta, gamma, h, cK, cC,
              max_iter, rtol_q, atol_q, rtol_r, atol_r, refactor_ratio, hole_idx, clearance, lim,
              free, pdof, red_idx, kind, dofs, md, tan, QF, VF, AF, FC, FN, NIT, NFAC, TERMS):
    """Up to ``ts.size`` full steps of size h of the generalized-α solver's modified Newton, starting
    with the factorization (G, H, Pinv, index) of its iteration matrix and refactorizing where
    the solver does.

    The same iteration as :meth:`~drillstring.integrators.generalized_alpha.GeneralizedAlpha._attempt`
    with a cached factorization and the extrapolated predictor, evaluated by :func:`balance_kernel`,
    refactorized by :func:`_refactor` where ``_attempt`` calls its ``factorize`` (a stale tangent
    that raised ‖R‖: at the iterate, then the iteration again; a slow contraction: at the new
    iterate), and the run's acceptance tests (finite state, :func:`~.resume._worst_excess` in the
    hole), step by step. Where ``_attempt`` would do what is not here (a line search after a fresh
    tangent, give up, a sparse factorization) or the state is not accepted, it stops before that
    step and returns, and the caller takes that step in Python from the last accepted state.

    State of the last accepted step in: q, v, a, g (its force), Ma (its M a), a_prev (the
    acceleration before it). ``fresh_start``: the state has no cached factorization (the run's
    start, after a checkpoint; G, H, Pinv empty, a_prev empty: the constant predictor): the
    first step factorizes at its predictor, as ``_attempt`` does without a cache. The model:
    ``md`` (its :class:`~drillstring.fem.kernels.ResidualData`), its DOF maps and point laws as
    :func:`balance_kernel` takes them, ``tan`` what :func:`_refactor` takes. cK, cC: the iteration matrix's coefficients for h (cM is in ``tan``'s constant blocks).
    Per step m of the batch: ts[m] its end time, PQ/PV/PA[m] the prescribed motions, PAR[m] the
    point laws' parameters at ts[m]. Accepted steps go to rows m of QF, VF, AF (full q, v, a), FC,
    FN (contact forces at the contact nodes), NIT (Newton iterations), NFAC (factorizations), TERMS
    (:func:`_terms_row`). Returns (accepted steps, reason: BATCH_FULL or BATCH_NEEDS_PYTHON; the
    factorization G, H, Pinv, the rows (6, n) R, g, a, v, q, M a of :func:`balance_kernel` and the
    acceleration before, all of the last accepted step: the state the batch leaves).
    """
    cm, cf = 1.0 - am, 1.0 - af
    bh2, gh = beta * h * h, gamma * h
    n, nf, nc = free.shape[0], md.grav.shape[0], md.cidx.shape[0]
    # Every array of the batch is allocated here, once: the evaluations write into them (an
    # allocation per evaluation costs, and fresh memory is cold). Rows (6, n) of balance_kernel:
    # four in turn, for the accepted state (q_n, ...), the one before it (its a is a_p, and the
    # batch returns it), the Newton iterate and the trial iterate; the full vectors and contact
    # forces of the iterate and the trial; the increments x of both.
    pool = np.empty((4, 6, n))
    fulls = np.empty((2, 3, nf))
    fcs = np.empty((2, nc, 4))
    fns = np.empty((2, nc))
    xs = np.empty((2, n))
    c0, v_tilde, Ma_n, f_n = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    ws = forces_workspace(md, nf, True)
    st = pv = -1                       # pool rows of the state and of the one before (−1: the caller's)
    q_n, v_n, a_n, g_n, Ma_last, a_p = q, v, a, g, Ma, a_prev
    last, a_before = np.empty((6, 0)), a     # the last accepted step's rows, its a_n (none yet)
    for m in range(ts.shape[0]):
        cur = 0                        # the two pool rows neither state holds: iterate and trial
        while cur == st or cur == pv:
            cur += 1
        tri = cur + 1
        while tri == st or tri == pv:
            tri += 1
        k = 0                          # fulls/fcs/fns/xs [k]: the iterate's, [1 − k]: the trial's
        x = xs[k]
        _predict_into(v_n, a_n, h, beta, gamma, a_p, c0, v_tilde, x)
        for i in range(n):
            Ma_n[i] = am * Ma_last[i]
            f_n[i] = af * g_n[i]
        red, full, fc, Fn = pool[cur], fulls[k], fcs[k], fns[k]
        nR, ref = _balance_into(x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf, pdof, PQ[m], PV[m], PA[m],
                                red_idx, kind, dofs, PAR[m], md, red, full, fc, Fn, ws)
        if not np.isfinite(nR):
            return m, BATCH_NEEDS_PYTHON, G, H, Pinv, last, a_before
        Gm, Hm, Pm = G, H, Pinv        # this step's factorization (the step's start: the last accepted)
        n_fac = 0
        fresh = False
        if m == 0 and fresh_start:     # no factorization cached: _attempt's factorize at the predictor
            Gm, Hm, Pm, ok = _refactor(full[0], full[1], tan, kind, dofs, PAR[m], red_idx, cK, cC)
            if not ok:
                return m, BATCH_NEEDS_PYTHON, G, H, Pinv, last, a_before
            n_fac = 1
            fresh = True
        prev = np.inf
        it = 0
        done = False
        while it < max_iter:
            it += 1
            d_neg = _bt_solve6(Gm, Hm, Pm, index, red[0])
            x_new = xs[1 - k]
            nd = _update_into(x, d_neg, 1.0, x_new)
            if not np.isfinite(nd):
                return m, BATCH_NEEDS_PYTHON, G, H, Pinv, last, a_before
            red2, full2, fc2, Fn2 = pool[tri], fulls[1 - k], fcs[1 - k], fns[1 - k]
            nR2, ref2 = _balance_into(x_new, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf, pdof, PQ[m], PV[m],
                                      PA[m], red_idx, kind, dofs, PAR[m], md, red2, full2, fc2, Fn2, ws)
            if nR2 > nR:
                if fresh:              # _attempt's line search: Python's step
                    return m, BATCH_NEEDS_PYTHON, G, H, Pinv, last, a_before
                # a stale tangent made things worse: _attempt rebuilds it at x and redoes the iteration
                Gm, Hm, Pm, ok = _refactor(full[0], full[1], tan, kind, dofs, PAR[m], red_idx, cK, cC)
                if not ok:
                    return m, BATCH_NEEDS_PYTHON, G, H, Pinv, last, a_before
                n_fac += 1
                fresh = True
                prev = np.inf
                continue
            x = x_new
            red, nR, ref, full, fc, Fn = red2, nR2, ref2, full2, fc2, Fn2
            cur, tri, k = tri, cur, 1 - k
            if nd <= rtol_q * np.sqrt(_dot(red[4])) + atol_q and nR <= rtol_r * ref + atol_r:
                done = True
                break
            ratio = nd / prev if np.isfinite(prev) and prev > 0.0 else 0.0
            prev = nd
            fresh = False
            if ratio > refactor_ratio:   # slow contraction: _attempt refactorizes at the new iterate
                Gm, Hm, Pm, ok = _refactor(full[0], full[1], tan, kind, dofs, PAR[m], red_idx, cK, cC)
                if not ok:
                    return m, BATCH_NEEDS_PYTHON, G, H, Pinv, last, a_before
                n_fac += 1
                fresh = True
                prev = np.inf
        if not done:
            return m, BATCH_NEEDS_PYTHON, G, H, Pinv, last, a_before
        qm, vm = red[4], red[3]
        if not np.isfinite(_dot(qm) + _dot(vm)):
            return m, BATCH_NEEDS_PYTHON, G, H, Pinv, last, a_before
        if hole_idx.shape[0] > 0 and _worst_excess(full[0], hole_idx, clearance, lim) >= 0:
            return m, BATCH_NEEDS_PYTHON, G, H, Pinv, last, a_before
        G, H, Pinv = Gm, Hm, Pm
        # the accepted step's rows, copied as loops (numba's slice assignment costs more)
        _copy_run(full[0], 0, QF[m], 0, nf)
        _copy_run(full[1], 0, VF[m], 0, nf)
        _copy_run(full[2], 0, AF[m], 0, nf)
        _copy_run(fc.reshape(4 * nc), 0, FC[m].reshape(4 * nc), 0, 4 * nc)
        _copy_run(Fn, 0, FN[m], 0, nc)
        NIT[m] = it
        NFAC[m] = n_fac
        _terms_row(kind, dofs, PAR[m], full[0], full[1], TERMS[m])
        a_p = a_before = a_n
        pv, st = st, cur               # the state's rows become the one before; the iterate's, the state
        last = red
        q_n, v_n, a_n, g_n, Ma_last = red[4], red[3], red[2], red[1], red[5]
    return ts.shape[0], BATCH_FULL, G, H, Pinv, last, a_before


class BatchStepper:
    """Steps of a run in batches of :func:`run_steps` (one compiled call per batch).

    ``advance(state, n)`` takes up to n steps of size dt from ``state`` (an accepted state of
    the generalized-α solver whose cache holds a block factorization for dt) and returns
    (accepted steps m, the state after them or None when m = 0); the steps' values are in the
    buffers ``last_t`` (m,), ``qf``, ``vf``, ``af`` (m, 6 nn), ``fc`` (m, nc, 4), ``fn`` (m, nc),
    ``n_iter``, ``n_fac`` (m,) and ``terms`` (m, 3: top-drive torque, WOB, TOB), overwritten by
    the next batch. With m < n the next step needs the solver's own ``step`` (see
    :func:`run_steps`). :meth:`usable` says whether a state can start a batch.

    The point laws (bit, top drive) are stateless (their ``commit`` does nothing; their law
    depends on t and constants alone): the batch evaluates them itself, and the run hands the
    terms only the batch's last state (their ``last``).
    """

    def __init__(self, prep, dt, size=128):
        from ..integrators.generalized_alpha import _StepCache
        self._cache_type = _StepCache
        self.model, self.solver, self.dt, self.size = prep.model, prep.solver, float(dt), int(size)
        self.hook = prep.problem._balance
        m = self.model
        n, nf, nc = m.n, 6 * m.n_nodes, m.contact_nodes.size
        self.free, self.red, self.pdof = self.hook.free, self.hook.red, self.hook.pdof
        # the laws' kinds and DOFs (constant in t), set here: the hook's own arrays are filled at
        # its first call only, and a resumed run with its cache restored starts with a batch
        self.kind, self.dofs = np.zeros_like(self.hook.kind), -np.ones_like(self.hook.dofs)
        for i, term in enumerate(self.hook.terms):
            kind, dofs, _ = term.compiled_law(0.0)
            self.kind[i] = kind
            self.dofs[i, :len(dofs)] = dofs
        B = self.size
        self.qf, self.vf, self.af = (np.empty((B, nf)) for _ in range(3))
        self.fc, self.fn = np.empty((B, nc, 4)), np.empty((B, nc))
        self.n_iter = np.zeros(B, np.int64)
        self.n_fac = np.zeros(B, np.int64)
        self.terms = np.zeros((B, 3))
        self.steps = self.residuals = 0      # counts: steps taken here and their residual evaluations
        self.t = np.empty(B)
        self._base, self._filled = None, 0
        n_p, n_law = self.pdof.size, self.kind.size
        self._PQ, self._PV, self._PA = (np.zeros((B, n_p)) for _ in range(3))
        self._PAR = np.zeros((B, n_law, _N_PAR))
        from .resume import PENETRATION_LIMIT
        if m.contact is not None and m.contact_nodes.size:
            idx = m.contact_nodes
            radius = np.asarray(m.contact.radius, float) * np.ones(m.n_nodes)
            self._hole = (np.ascontiguousarray(idx, np.int64), np.ascontiguousarray(m.contact_clearance, float),
                          np.ascontiguousarray(PENETRATION_LIMIT * radius[idx]))
        else:
            self._hole = (np.zeros(0, np.int64), np.zeros(0), np.zeros(0))
        opt = self.solver.newton
        self._newton = (int(opt.max_iter), float(opt.rtol_q), float(opt.atol_q), float(opt.rtol_r),
                        float(opt.atol_r), float(opt.refactor_ratio))
        # the iteration matrix for dt as the solver's factorize asks the model for it (its
        # coefficients; FEModel.iteration_matrix's pieces: constant blocks, tangent kernel's arrays)
        sv, h = self.solver, self.dt
        am, af, beta, gamma = sv.alpha_m, sv.alpha_f, sv.beta, sv.gamma
        cM = (1.0 - am) / (beta * h * h)
        self._cC, self._cK = float((1.0 - af) * gamma / (beta * h)), float(1.0 - af)
        none = np.zeros(0)
        self._tan = (m._tangent_args(none, none, True, 1.0)[2:], m._tangent_node_args(True), m._fr,
                     *m._constant_blocks(cM, self._cC, self._cK))
        self.factorizations = 0
        self._none3, self._none1 = np.zeros((0, 6, 6)), np.zeros(0)
        self._index = np.ascontiguousarray(m._free_idx, np.int64)     # the block matrix's (iteration_matrix)

    def usable(self, state) -> bool:
        """Whether ``state`` can start a batch: a full step next, and either no cache (the run's
        start, after a checkpoint: the batch factorizes first) or its factorization cached for dt
        in block form with the extrapolated predictor's previous acceleration."""
        c = state.cache
        s = self.solver
        if not (state.h is None and s.newton.reuse_factorization and s.predictor == "extrapolated"):
            return False
        if c is None:
            return True
        return (isinstance(c, self._cache_type) and c.fact is not None and c.a is state.a
                and c.h == self.dt and getattr(c.fact, "_kind", None) == "block"
                and abs(c.fact.tag - self.dt) <= 1e-12 * self.dt and c.a_prev.shape == state.a.shape)

    def _rows(self, t0, n):
        """Offset j0 of the precomputed rows (times, prescribed motions, law parameters) of the
        steps after t0 and how many of the n wanted are there (fewer near the buffer's end): kept
        from batch to batch, since a batch often stops early at a refactorization."""
        f = self._filled
        if f and t0 == self._base:
            j0 = 0
        else:
            i = int(np.searchsorted(self.t[:f], t0)) if f else 0
            j0 = i + 1 if i < f and self.t[i] == t0 else -1
        if j0 < 0 or (f - j0 < n and f - j0 < self.size // 4):   # a short rest: refill from t0
            t = t0
            terms = self.hook.terms
            motions = [pm.motion for pm in self.model.prescribed]   # FEModel.prescribed_at's values
            ts, pres, laws = [], [], []
            for _ in range(self.size):   # the times and time-dependent parameters of the steps
                t = t + self.dt          # as the solver's t0 + dt, step after step
                ts.append(t)
                pres.append([motion(t) for motion in motions])
                laws.append([term.compiled_law(t)[2] for term in terms])
            self.t[:] = ts               # one conversion per batch, not three small arrays per step
            if motions:
                P = np.array(pres, float)
                self._PQ[:], self._PV[:], self._PA[:] = P[:, :, 0], P[:, :, 1], P[:, :, 2]
            for i in range(len(terms)):
                par = np.array([row[i] for row in laws], float)
                self._PAR[:, i, :par.shape[1]] = par
            self._base, self._filled, j0 = t0, self.size, 0
        return j0, min(n, self._filled - j0)

    def advance(self, state, n_max):
        j0, n = self._rows(state.t, min(int(n_max), self.size))
        sl = slice(j0, j0 + n)
        ts = self.t[sl]
        c = state.cache
        fresh = c is None
        if fresh:    # as _attempt without a cache: M a by the model's mass matrix, constant predictor
            G = H = Pinv = self._none3
            index, Ma, a_prev, tag = self._index, np.asarray(self.model.mass() @ state.a, dtype=float), self._none1, self.dt
        else:
            G, H, Pinv, index = c.fact._lu
            Ma, a_prev, tag = c.Ma, c.a_prev, c.fact.tag
        sv = self.solver
        m, why, G1, H1, P1, last, a_before = run_steps(
            state.q, state.v, state.a, state.force, Ma, a_prev, G, H, Pinv, index, fresh, ts,
            self._PQ[sl], self._PV[sl], self._PA[sl], self._PAR[sl], sv.alpha_m, sv.alpha_f, sv.beta, sv.gamma,
            self.dt, self._cK, self._cC, *self._newton, *self._hole, self.free, self.pdof, self.red, self.kind,
            self.dofs, self.model.kernel_args, self._tan, self.qf,
            self.vf, self.af, self.fc, self.fn, self.n_iter, self.n_fac, self.terms)
        self.last_t = ts[:m]
        self.steps += m
        self.residuals += m + int(self.n_iter[:m].sum())
        if m == 0:
            return 0, None
        n_fac = int(self.n_fac[:m].sum())
        self.factorizations += n_fac
        fact = c.fact if n_fac == 0 else Factorization.block(G1, H1, P1, index, tag)
        _, g, a, v, q, Ma = last        # rows of the last step's own array (as the Python step's state)
        cache = self._cache_type(fact, a, Ma, a_before if m > 1 else state.a, self.dt)
        new = type(state)(float(ts[m - 1]), q, v, a, g, None, state.n_ok + m, cache)
        return m, new


def batch_stepper(prep, dt):
    """A :class:`BatchStepper` for the run of ``prep``, or None where its steps need Python:
    another integrator than generalized-α with the extrapolated predictor, or a model the fused
    evaluation does not cover (:func:`fused_balance`)."""
    from ..integrators import GeneralizedAlpha
    if not isinstance(prep.solver, GeneralizedAlpha) or prep.problem.balance is None:
        return None
    if getattr(prep.problem, "_balance", None) is None or prep.solver.predictor != "extrapolated":
        return None
    return BatchStepper(prep, dt)
__all__ = ["balance_kernel", "fused_balance", "run_steps", "BatchStepper", "batch_stepper"]
