"""Static equilibrium with wall contact: Newton with line search, pseudo-transient continuation,
a stability check past buckling, and load stepping.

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

Buckled strings (sliding with WOB: the compression reaches the vertical pipe above the
kick-off): the compressed vertical pipe has no lateral support until it reaches the wall, the
straight state is a saddle, and the tangent has near-zero and negative lateral pivots. Newton's
step there is metres long in a few nodes, the half-clearance cap shrinks the whole step to
~1e-4 of itself and the iteration stalls (the Jinqian case sliding at 50 kN stalled at
‖r‖ = 7e4 N; load stepping from λ → 0 does not help, the unloaded string floats off the wall).
Three additions handle it:

* pseudo-transient continuation (Kelley & Keyes 1998, "switched evolution relaxation"): solve
  (K + s D) Δq = −r with D the lateral (v, w) DOFs and a pseudo-stiffness s (N/m per DOF) that
  falls with the residual, s = s₀ ‖r‖/‖r₀‖ (≤ s₀, ×4 after a rejected step). Every shifted
  tangent is regular; as r → 0, s → 0 and the step becomes Newton's (quadratic at the end).
  It is implicit Euler on the pseudo-time flow q̇ = −D⁻¹ r: a mode of eigenvalue λ < 0 (a
  saddle's) is amplified by s/(s + λ) per step, which is > 1 only while s > |λ| and falls
  below 1 in magnitude once s < |λ|/2 — a continuation whose s falls freely converges onto
  saddles like Newton. Hence **inertia control** (``StaticOptions.inertia_control``): s is
  kept where K_lin + s D has no negative pivot (Sylvester's law on one banded factorization;
  raised ×4 until it has none, allowed to fall ×4 per step), so the pseudo-time descent leaves a
  saddle along its unstable modes and s → 0 (Newton's finish) only about a stable state;
* stability past buckling: the measure is the inertia of the symmetric linearization
  K_lin(P, frictionless contact springs) — the modal analysis's matrix; why it and not the
  symmetric part of the (non-symmetric) tangent: :mod:`.stability`. When the continuation
  creeps at a saddle the state is displaced along its most unstable mode (of K_lin φ = ω² M φ,
  scaled so the largest lateral motion is the local radial clearance: the pipe is put on the
  wall) and the continuation is run again; a state Newton converged to is pushed that way
  only with ``StaticOptions(stabilize=True)``, until no negative pivot is left (or
  ``max_perturb`` tries). ``StaticState.unstable_modes`` counts the negative pivots of the
  state returned.
* a buckled string needs a fine enough mesh: contact acts at the nodes, so an element whose
  compression exceeds 12 EI/L² (its span's Euler load with both nodes on the wall) has no
  stable state at all (:mod:`.stability`; the Jinqian well's 8.5 m vertical elements carry at
  most 92.7 kN). The solver then returns the saddle it found with its negative pivots and a
  warning naming those elements and the element length that would do.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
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
    # pseudo-transient continuation: starting lateral pseudo-stiffness (N/m per DOF; of the
    # order of the bending stiffness 48EI/L³ of a 6 m drill-pipe span, 1.3e5 N/m) and its
    # iterations; after as many the state is checked for buckling modes (the pipe creeps to the wall)
    ptc_shift: float = 1e5
    ptc_iter: int = 150
    # continuations from a stable state that creeps at most: a helix in a vertical hole is
    # nearly neutral round the hole (the static friction is axial only) and settles over
    # ~1000 iterations (the Jinqian case sliding at 50 kN: ‖r‖∞ 3 N → 1e-5 N, the hook load
    # changing by 3 N of 276 kN on the way)
    ptc_rounds: int = 20
    # past buckling (module docstring): pushes along unstable modes while the continuation
    # creeps, at most; ``stabilize`` also pushes a state that Newton converged to a saddle (off by
    # default: it costs minutes on a whole well and changed the hook load by 42 N of 41 kN in
    # a 600 m well sliding at 50 kN; the negative pivots left are counted either way)
    stabilize: bool = False
    max_perturb: int = 8
    # inertia control of the continuation (module docstring): the shift s is kept where
    # K_lin + s D has no negative pivot, so the pseudo-time step cannot settle on a saddle
    inertia_control: bool = True

    def __post_init__(self):
        if not self.tol > 0:
            raise CaseError("static.tol", self.tol, "> 0")
        if self.max_iter < 1:
            raise CaseError("static.max_iter", self.max_iter, ">= 1")
        if not self.ptc_shift > 0:
            raise CaseError("static.ptc_shift", self.ptc_shift, "> 0 N/m")
        if self.ptc_iter < 1:
            raise CaseError("static.ptc_iter", self.ptc_iter, ">= 1")
        if self.ptc_rounds < 0:
            raise CaseError("static.ptc_rounds", self.ptc_rounds, ">= 0")
        if self.max_perturb < 0:
            raise CaseError("static.max_perturb", self.max_perturb, ">= 0")


@dataclass(frozen=True)
class StaticState:
    """Equilibrium: free DOFs q, full q, the kinematic velocity used, reactions (full), iterations;
    ``unstable_modes``: negative pivots of the linearization left (0: stable or not checked, −1:
    not decidable)."""

    q: np.ndarray
    q_full: np.ndarray
    v_kin: np.ndarray
    reactions: np.ndarray
    iterations: int
    residual_norm: float
    unstable_modes: int = 0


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
    q_stall = None
    if not ok:   # a buckled or barely supported string: pseudo-transient continuation from the guess
        q_new = qg.copy()
        rn_ref = float(np.linalg.norm(model.static_residual(q_new, v_kin, 1.0)))
        perturbed = stable_rounds = 0
        rn_last = np.inf
        while True:
            ok, q_new, it, rn = _ptc(model, q_new, v_kin, tol, options, rn_ref)
            total += it
            if ok:
                log.info("static: converged by pseudo-transient continuation (%d iterations in all, ‖r‖ = %.3g N)",
                         total, rn)
                break
            # the continuation creeps: a string that is buckling slowly; push it along its mode
            n_neg, step = _unstable_step(model, q_new)
            push = step is not None and perturbed < options.max_perturb
            log.info("static: continuation at ‖r‖ = %.3g N with %d negative pivot(s)%s", rn, n_neg,
                     ": displaced along the most unstable mode" if push else "")
            if push:
                perturbed += 1
                q_new = q_new + step
                continue
            if step is not None and not options.inertia_control:
                break
            if step is None:
                # stable, and close: full Newton steps (the monotone test of the continuation
                # rejects the first one, which presses a node into the wall and raises ‖r‖ ×100),
                # then Newton with its line search; else more continuation (a stable state that
                # creeps, towards the wall or round a vertical hole)
                ok, q_pol, it, rn = _newton_full(model, q_new, v_kin, tol, options)
                total += it
                if not ok:
                    ok, q_pol, it, rn = _newton(model, q_new.copy(), v_kin, 1.0, tol, options)
                    total += it
                if ok:
                    q_new = q_pol
                    log.info("static: converged by pseudo-transient continuation and Newton (%d iterations "
                             "in all, ‖r‖ = %.3g N)", total, rn)
                    break
            # (a saddle with the pushes spent: the inertia-controlled continuation leaves it by itself,
            # unless it no longer moves: no stable state within its reach, e.g. over-long elements)
            stable_rounds += 1
            if stable_rounds > options.ptc_rounds or (step is not None and rn >= (1.0 - 1e-6) * rn_last):
                break
            rn_last = rn
        q_stall = q_new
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
                    f"(‖r‖ = {rn:.3g} N, tolerance {tol:.3g} N)" + _mesh_hint(model, q_stall))
            dlam /= 2.0
            log.info("static: cutting the load step to %.4f", dlam)
    q = q_conv
    if options.stabilize:
        q, unstable, it = _stabilize(model, q, v_kin, tol, options)
        total += it
    else:
        unstable = _unstable_count(model, q)
    qf, _, _ = model.expand(q, 0.0)
    rfull = _full_static_residual(model, qf, v_kin, 1.0)
    reactions = np.where(model.free, 0.0, rfull)
    return StaticState(q, qf, v_kin, reactions, total, _norm(rfull[model.free]), unstable)


def _all_lateral(model):
    """Reduced indices of the lateral DOFs (v, w) of every node."""
    red = model.asm.reduced_index
    nodes = np.arange(model.n_nodes)
    idx = np.concatenate([red[6 * nodes + 1], red[6 * nodes + 2]])
    return idx[idx >= 0]


def _ptc(model, q, v_kin, tol, opt, rn_ref=None):
    """Pseudo-transient continuation at full load (module docstring): (K + s D) Δq = −r,
    s = s₀ min(1, ‖r‖₂/‖r₀‖₂), ×4 after a step that doubles ‖r‖₂; ‖r₀‖₂ = ``rn_ref`` (the
    residual of the first start, so that a continuation resumed near equilibrium is not damped
    as hard as the first) or the start's. Returns (ok, q, iterations, ‖r‖∞)."""
    D = np.zeros(model.n)
    D[_all_lateral(model)] = 1.0
    lat, cap = _step_cap(model)
    r = model.static_residual(q, v_kin, 1.0)
    rn = float(np.linalg.norm(r))
    rn0 = rn if rn_ref is None else max(rn_ref, rn)
    s = opt.ptc_shift * min(1.0, rn / max(rn0, 1e-300))
    s_pd = 0.0
    for it in range(1, opt.ptc_iter + 1):
        if _norm(r) <= tol:
            return True, q, it - 1, _norm(r)
        if opt.inertia_control:
            s = s_pd = _definite_shift(model, q, D, max(s, 0.25 * s_pd), 1e3 * opt.ptc_shift)
        A = (model.static_tangent(q, v_kin, 1.0) + sp.diags(s * D)).tocsc()
        try:
            dq = spla.splu(A).solve(-r)
        except RuntimeError:   # singular even with the shift (no lateral DOF carries it): stiffer
            s *= 4.0
            continue
        a = _capped(dq, lat, cap)
        qt = q + a * dq
        rt = model.static_residual(qt, v_kin, 1.0)
        nt = float(np.linalg.norm(rt))
        if not np.isfinite(nt) or nt > 2.0 * rn:
            s *= 4.0
            continue
        q, r, rn = qt, rt, nt
        s = opt.ptc_shift * min(1.0, rn / max(rn0, 1e-300))
    return _norm(r) <= tol, q, opt.ptc_iter, _norm(r)


def _definite_shift(model, q, D, s, s_max):
    """The smallest s' = 4ᵏ s (k ≥ 0; at least 1 N/m once raised) up to ``s_max`` for which
    K_lin(q) + s' D has no negative pivot (Sylvester: the shifted linearization is positive
    definite), so that the step (K + s' D) Δq = −r cannot converge onto a saddle; s itself for a
    string in tension, or when no lateral shift up to s_max makes it definite (a mode of the
    rotations: an element longer than its span's Euler length, :mod:`.stability`)."""
    from .modal import negative_eigenvalues
    from .stability import linearized_stiffness

    qf, _, _ = model.expand(q, 0.0)
    if model.contact is None or not np.any(model.axial_forces(qf) < 0):
        return s
    K = linearized_stiffness(model, qf)
    t = s
    while t <= s_max:
        if negative_eigenvalues((K + sp.diags(t * D)).tocsc()) == 0:
            return t
        t = max(4.0 * t, 1.0)
    return s


def _newton_full(model, q, v_kin, tol, opt, max_iter=30):
    """Newton without line search (half-clearance cap only), from a state close to equilibrium.
    Returns (ok, q, iterations, ‖r‖∞); q is the start again when it does not converge."""
    lat, cap = _step_cap(model)
    qt = q.copy()
    r = model.static_residual(qt, v_kin, 1.0)
    for it in range(1, max_iter + 1):
        if _norm(r) <= tol:
            return True, qt, it - 1, _norm(r)
        try:
            dq = spla.splu(model.static_tangent(qt, v_kin, 1.0).tocsc()).solve(-r)
        except RuntimeError:
            break
        a = _capped(dq, lat, cap)
        qt = qt + a * dq
        r = model.static_residual(qt, v_kin, 1.0)
        if not np.all(np.isfinite(r)):
            break
    if _norm(r) <= tol:
        return True, qt, max_iter, _norm(r)
    return False, q, max_iter, _norm(model.static_residual(q, v_kin, 1.0))


def _unstable_count(model, q):
    """Negative pivots of the linearization at q (0 for a string in tension everywhere)."""
    from .stability import overlong_elements, unstable_modes

    qf, _, _ = model.expand(q, 0.0)
    n_neg = unstable_modes(model, qf)
    if n_neg > 0:
        over = overlong_elements(model, qf)
        log.warning("static: the equilibrium found is past buckling (%d negative pivot(s) of the "
                    "linearized stiffness)%s", n_neg,
                    "; StaticOptions(stabilize=True) pushes it to a stable state" if over is None else
                    (": the elements between %.0f and %.0f m MD carry more compression than 12 EI/L², "
                     "the Euler load of a span held at both nodes, and have no stable state on this "
                     "mesh; elements of %.2f m or less there would (a margin of 2)" % over))
    return n_neg


def _mesh_hint(model, q) -> str:
    """'' or, when the continuation's last state has elements beyond their span Euler load, why no
    stable state exists on this mesh (:mod:`.stability`) and the element length that would do."""
    from .stability import overlong_elements

    if q is None or model.contact is None:
        return ""
    over = overlong_elements(model, model.expand(q, 0.0)[0])
    if over is None:
        return ""
    return ("; the elements between %.0f and %.0f m MD carry more compression than 12 EI/L², the Euler "
            "load of a span held at both nodes: no stable state exists on this mesh (mesh.zone elements "
            "of %.2f m or less there would do)" % over)


def _unstable_step(model, q):
    """(negative pivots of the linearization at q, a displacement along its most unstable mode
    scaled so the largest lateral motion is that node's radial clearance, or None when the state
    is stable, in tension everywhere, or no mode is found)."""
    from .buckling import contact_springs   # fem.buckling imports this module
    from .modal import negative_eigenvalues

    if model.contact is None:
        return 0, None
    qf, _, _ = model.expand(q, 0.0)
    P = model.axial_forces(qf)
    if not np.any(P < 0):     # a string in tension everywhere cannot have buckled
        return 0, None
    Ks = model.linear_stiffness(P, contact_springs(model, qf)).tocsc()
    n_neg = negative_eigenvalues(Ks)
    if n_neg <= 0:
        return n_neg, None
    # The most negative ω² (1/s²), by shift-invert at σ = 0: the generalized eigenvalues below 0
    # are as many as K's negative pivots (Sylvester), and they are exactly the n_neg smallest
    # algebraic 1/ω², far from the positive ones, so Lanczos takes a few dozen iterations. (A
    # shift far below them, σ = −1e4 s⁻² against ω² of −0.05 … −8 s⁻², left them and the lowest
    # positive ones nearly equidistant from σ: 184 000 iterations, 15–30 s per call.)
    v0 = np.random.default_rng(0).standard_normal(Ks.shape[0])    # reproducible runs
    M = model.mass().tocsc()
    try:
        w2, phi = spla.eigsh(Ks, k=min(n_neg, Ks.shape[0] - 2), M=M, sigma=0.0, which="SA", v0=v0)
    except (spla.ArpackNoConvergence, spla.ArpackError, RuntimeError):
        try:   # K singular at σ = 0 (a zero ω²): a shift below the negative ones
            w2, phi = spla.eigsh(Ks, k=min(n_neg, 6), M=M, sigma=-1e4, which="LM", v0=v0)
        except (spla.ArpackNoConvergence, spla.ArpackError, RuntimeError) as exc:
            log.warning("static: no unstable mode found (%s)", exc)
            return n_neg, None
    phi = phi[:, int(np.argmin(w2))]
    lat, clr = _lateral_index(model)
    j = int(np.argmax(np.abs(phi[lat])))
    # a mode's sign is arbitrary (ARPACK's differs between shifts and versions): the node that
    # moves most moves by +its clearance, so the run does not depend on the eigensolver's choice
    return n_neg, phi * (clr[j] / (phi[lat][j] if phi[lat][j] != 0.0 else 1e-300))


def _stabilize(model, q, v_kin, tol, opt):
    """Displace a converged saddle along its most unstable mode and re-converge (module docstring).
    Returns (q, negative pivots left, iterations)."""
    rn_ref = _norm(model.gravity_full + model.loads_full) * np.sqrt(model.n)   # a load-scale ‖r₀‖₂
    total = 0
    n_neg = 0
    for k in range(opt.max_perturb + 1):
        n_neg, step = _unstable_step(model, q)
        if step is None or k == opt.max_perturb:
            break
        ok, q_new, it, rn = _ptc(model, q + step, v_kin, tol, opt, rn_ref)
        total += it
        log.info("static: %d negative pivot(s); displaced along the most unstable mode: %s in %d iterations",
                 n_neg, "converged" if ok else "no convergence", it)
        if not ok:
            break
        q = q_new
    if n_neg > 0:
        log.warning("static: the equilibrium found is past buckling (%d negative pivot(s) of the "
                    "linearized stiffness)", n_neg)
    return q, max(n_neg, 0) if n_neg >= 0 else -1, total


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


def _step_cap(model):
    """(lateral DOFs of the contact nodes, their step cap m): a Newton step may not move a node
    across more than half its clearance: the contact is a stiff penalty and a linear prediction
    far beyond the next contact state is meaningless."""
    lat, clr = _lateral_index(model)
    return lat, 0.5 * np.maximum(clr, 1e-3)


def _capped(dq, lat, cap) -> float:
    """The fraction (≤ 1) of the step ``dq`` that keeps every lateral move within its cap."""
    if not lat.size:
        return 1.0
    return min(1.0, float(np.min(cap / np.maximum(np.abs(dq[lat]), 1e-300))))


STALL = 40   # Newton iterations without a halving of ‖r‖ that count as a stall


def _newton(model, q, v_kin, lam, tol, opt):
    r = model.static_residual(q, v_kin, lam)
    rn = _norm(r)
    lat, cap = _step_cap(model)
    window = rn
    for it in range(1, opt.max_iter + 1):
        if rn <= tol:
            return True, q, it - 1, rn
        # stalled (the capped steps of a buckled string): no halving of ‖r‖ in STALL iterations
        if it % STALL == 0:
            if rn > 0.5 * window:
                return False, q, it, rn
            window = rn
        K = model.static_tangent(q, v_kin, lam).tocsc()
        try:
            dq = spla.splu(K).solve(-r)
        except RuntimeError:   # singular tangent: an unsupported string (buckled, lost contact)
            return False, q, it, rn
        # backtracking line search on ‖r‖₂ (Armijo-like decrease), from the capped step
        a = _capped(dq, lat, cap)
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
