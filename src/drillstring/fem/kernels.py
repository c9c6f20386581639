"""Compiled kernels of the FE model's hot path: one pass over elements, one over nodes.

The residual is evaluated in the elements' chord frames: d = T q + s·(d_geom − d_free), with T
stored as its four 3×3 blocks ``Tb`` (36,ne), and the chord-frame matrices K₀, K_G, M, C₀ and
G kept only on their nonzero pattern, row by row: ``rp`` (13,) row pointers into ``col`` (k,),
values ``ev`` (3,k,ne) for K₀, K_G, M (Rayleigh C₀ = αM + βK₀), and ``grp``, ``gcol``, ``gv``
(k,ne) for G. That is a quarter of the work and memory of the dense node-frame blocks Tᵀ K T;
internal, Rayleigh, gyroscopic and inertia forces come from the same few sweeps, laid out with
the elements last so that each sweep vectorizes over elements.

``slots`` map every entry of an element (12×12) or node (6×6) block, in C order, to its place in
the reduced CSR data array (the trash slot nnz for entries on fixed DOFs), see
:class:`~drillstring.fem.assembly.Assembler`.

Node terms (wall contact and friction, unbalance, fluid drag, springs, point masses) come from
the per-node laws of :mod:`.contact` and :mod:`.loads`; ``cpar`` (nc,10) holds the contact
parameters (clearance, radius, stiffness, damping, friction, v_reg, delta_s, static friction,
Stribeck speed, pull: :func:`.contact.contact_node`; 9 columns: no pull) of the nodes
``cidx``. Zero-length arrays switch a term off (``me``, ``dcoef``, ``af``).

The tangent (K = ∂r/∂q, C = ∂r/∂v of the state-dependent terms, into CSR data or node blocks)
is :mod:`.tangent`; it reads the same data layout.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from . import lanes_gen
from ._lanes import LANES, NOUT, NROW, element_lanes
from .contact import contact_law_into, contact_pass, contact_pass_into
from .loads import drag_node, unbalance_node

_DRAG_V_REG = 1e-4   # m/s, regularization of |V| in the fluid drag


class ResidualData(NamedTuple):
    """The model's arrays of a dynamic residual, one record for the compiled callers
    (:func:`residual_kernel`, :func:`dynamic_forces`, ``drillstring.transient.fused``): a term
    of the residual added to the model is added here once, not to every signature.

    Mfp (n_p, n): mass coupling of the prescribed DOFs; grav, loads (6 nn,): gravity and nodal
    loads; Pfix (ne,), geo (0 none, 1 state, 2 fixed): the geometric stiffness' axial force;
    ray_a, ray_b: Rayleigh α, β; Tb, dmis, EAL, rp, col, ev, grp, gcol, gv: the chord-frame element
    data (module docstring); cidx, cpar: contact nodes and parameters; me, ub: unbalance m·e and
    phase per node (me empty: none); dcoef: drag per node (empty: none); sdof, sk: grounded
    springs; bnode, bM, bG: point masses (mass and gyroscopic blocks); lanes: the element data
    of the dynamic element pass in chunks of lanes (:func:`lanes_data`; no chunks: the pattern
    pass); runs: the free DOFs as runs of consecutive DOFs (:func:`free_runs`).
    """

    Mfp: np.ndarray
    grav: np.ndarray
    loads: np.ndarray
    Pfix: np.ndarray
    geo: int
    ray_a: float
    ray_b: float
    Tb: np.ndarray
    dmis: np.ndarray
    EAL: np.ndarray
    rp: np.ndarray
    col: np.ndarray
    ev: np.ndarray
    grp: np.ndarray
    gcol: np.ndarray
    gv: np.ndarray
    cidx: np.ndarray
    cpar: np.ndarray
    me: np.ndarray
    ub: np.ndarray
    dcoef: np.ndarray
    sdof: np.ndarray
    sk: np.ndarray
    bnode: np.ndarray
    bM: np.ndarray
    bG: np.ndarray
    lanes: np.ndarray
    runs: np.ndarray


def free_runs(free):
    """The free DOFs ``free`` (sorted full indices) as runs of consecutive DOFs, (nr, 3) int64:
    reduced index k0, full index i0, length. A string has a few fixed DOFs among thousands of
    free ones, so the copies between reduced and full vectors become a few contiguous sweeps
    that vectorize instead of one indexed store per DOF."""
    free = np.asarray(free, np.int64)
    if free.size == 0:
        return np.zeros((0, 3), np.int64)
    cut = np.nonzero(np.diff(free) != 1)[0] + 1
    k0 = np.concatenate(([0], cut))
    k1 = np.concatenate((cut, [free.size]))
    return np.ascontiguousarray(np.stack([k0, free[k0], k1 - k0], axis=1), np.int64)


@njit(cache=True)
def _gather(x, out):
    """out[c, e] = x[6 e + c]: element DOFs (12, ne) of a full vector, elements last."""
    ne = out.shape[1]
    for e in range(ne):
        for c in range(12):
            out[c, e] = x[6 * e + c]


@njit(cache=True)
def _scatter_add(fe, out):
    """out[6 e + c] += fe[c, e]."""
    ne = fe.shape[1]
    for e in range(ne):
        for c in range(12):
            out[6 * e + c] += fe[c, e]


@njit(cache=True, fastmath={"contract"})
def _rotate(Tb, x, out, transpose):
    """out = T x (or Tᵀ x) per element, x and out (12, ne), Tb (36, ne) = T's 3×3 blocks (b, i, j)."""
    ne = x.shape[1]
    for b in range(4):
        for i in range(3):
            r = out[3 * b + i]
            if transpose:
                t0, t1, t2 = Tb[9 * b + i], Tb[9 * b + 3 + i], Tb[9 * b + 6 + i]
            else:
                t0, t1, t2 = Tb[9 * b + 3 * i], Tb[9 * b + 3 * i + 1], Tb[9 * b + 3 * i + 2]
            x0, x1, x2 = x[3 * b], x[3 * b + 1], x[3 * b + 2]
            for e in range(ne):
                r[e] = t0[e] * x0[e] + t1[e] * x1[e] + t2[e] * x2[e]


@njit(cache=True)
def _chord_state(qf, Tb, EAL, Pfix, geo, xe, d, P):
    """d = T q (12, ne) in the chord frames (xe: scratch) and the axial force P (ne,): from the
    chord stretch EA/L (d₆ − d₀) for geo 1, Pfix for geo 2, 0 for geo 0."""
    _gather(qf, xe)
    _rotate(Tb, xe, d, False)
    for e in range(d.shape[1]):
        P[e] = EAL[e] * (d[6, e] - d[0, e]) if geo == 1 else (Pfix[e] if geo == 2 else 0.0)


@njit(cache=True)
def _rows(rp, col, vals, x, out, add):
    """out[i] (+)= Σ_k vals[k] x[col[k]] over the pattern's row i (all (·, ne), elements last)."""
    ne = x.shape[1]
    for i in range(12):
        r = out[i]
        if not add:
            r[:] = 0.0
        for k in range(rp[i], rp[i + 1]):
            vk = vals[k]
            xk = x[col[k]]
            for e in range(ne):
                r[e] += vk[e] * xk[e]


@njit(cache=True)
def _rows_dynamic(rp, col, ev, d, dd, da, P, ray_a, ray_b, fc, fa):
    """fc[i] = Σ_k (K₀ + P K_G)[k] d[col k] + (αM + βK₀)[k] ḋ[col k] and, if da has rows,
    fa[i] = Σ_k M[k] a[col k], over the pattern's row i: one sweep for all of the element
    matrices that share the pattern (Rayleigh C₀ formed on the fly: less memory to stream)."""
    ne = d.shape[1]
    inertia = da.shape[0] > 0
    for i in range(12):
        r = fc[i]
        r[:] = 0.0
        if inertia:
            ra = fa[i]
            ra[:] = 0.0
        for k in range(rp[i], rp[i + 1]):
            j = col[k]
            k0, kg, mk = ev[0, k], ev[1, k], ev[2, k]
            dj, ddj = d[j], dd[j]
            if inertia:
                daj = da[j]
                for e in range(ne):
                    r[e] += (k0[e] + P[e] * kg[e]) * dj[e] + (ray_b * k0[e] + ray_a * mk[e]) * ddj[e]
                    ra[e] += mk[e] * daj[e]
            else:
                for e in range(ne):
                    r[e] += (k0[e] + P[e] * kg[e]) * dj[e] + (ray_b * k0[e] + ray_a * mk[e]) * ddj[e]


@njit(cache=True)
def element_pass(qf, vf, af, dyn, scale, geo, Pfix, Tb, dmis, EAL, rp, col, ev, grp, gcol, gv, ray_a, ray_b,
                 f, fm, P):
    """Element forces into full vectors, vectorized over elements (arrays (·, ne)).

    f += Σ Tᵀ[(K₀ + P K_G) d + dyn·((αM + βK₀) ḋ + Ω G ḋ)], fm += Σ Tᵀ M T a (dyn, if af is given),
    d = T q + scale·dmis, ḋ = T v, Ω the element's mean spin. P (ne,) receives the axial force:
    geo 1 from the state (EA/L of the chord stretch of T q), 2 from Pfix, 0 none (K_G left out).
    """
    ne = Tb.shape[1]
    xe = np.empty((12, ne))
    d = np.empty((12, ne))
    w = np.empty((12, ne))
    fc = np.empty((12, ne))
    _chord_state(qf, Tb, EAL, Pfix, geo, xe, d, P)
    for i in range(12):
        di = d[i]
        mi = dmis[i]
        for e in range(ne):
            di[e] += scale * mi[e]
    if dyn:
        dd = np.empty((12, ne))
        _gather(vf, xe)
        _rotate(Tb, xe, dd, False)
        spin = 0.5 * (xe[3] + xe[9])
        inertia = af.shape[0] > 0
        if inertia:
            da = np.empty((12, ne))
            fa = np.empty((12, ne))
            _gather(af, xe)
            _rotate(Tb, xe, da, False)
        else:
            da = np.empty((0, ne))
            fa = da
        _rows_dynamic(rp, col, ev, d, dd, da, P, ray_a, ray_b, fc, fa)
        _rows(grp, gcol, gv, dd, w, False)
        for i in range(12):
            fi = fc[i]
            wi = w[i]
            for e in range(ne):
                fi[e] += spin[e] * wi[e]
        if inertia:
            _rotate(Tb, fa, w, True)
            _scatter_add(w, fm)
    else:
        _rows(rp, col, ev[0], d, fc, False)
        if geo != 0:
            _rows(rp, col, ev[1], d, w, False)
            for i in range(12):
                fi = fc[i]
                wi = w[i]
                for e in range(ne):
                    fi[e] += P[e] * wi[e]
    _rotate(Tb, fc, w, True)
    _scatter_add(w, f)


# the compact element data of :func:`compact_element_data`: the x–y bending plane as the upper
# triangle of a symmetric 4×4 (row-major), the x–z plane the same through S = diag(1, −1, 1, −1)
PLANE_Y = (1, 5, 7, 11)
PLANE_Z = (2, 4, 8, 10)
_SIGN_Z = (1.0, -1.0, 1.0, -1.0)
_UPPER = ((0, 1, 2, 3), (1, 4, 5, 6), (2, 5, 7, 8), (3, 6, 8, 9))   # (i, j) → slot of the upper triangle
_BARS = ((0, 6), (3, 9))                                             # axial, torsion


def compact_element_data(K0e, KGe, Me, Ge):
    """The chord-frame element matrices (ne,12,12) in the compact form of the dynamic element
    pass (:func:`lanes_data`, :func:`element_pass_lanes`), or None where they do not have its structure (checked by
    rebuilding them exactly): plane (3,10,ne) for K₀, K_G, M of the x–y plane, bars (2,2,3,ne)
    for K₀ and M of the axial and torsion bars ((0,0), (0,1), (1,1)), G (16,ne) the block
    G[PLANE_Z, PLANE_Y] (G[PLANE_Y, PLANE_Z] is minus its transpose, the rest zero)."""
    ne = K0e.shape[0]
    py, pz, sz = np.array(PLANE_Y), np.array(PLANE_Z), np.array(_SIGN_Z)
    iu, ju = np.triu_indices(4)
    plane = np.stack([A[:, py[iu], py[ju]].T for A in (K0e, KGe, Me)])
    bars = np.stack([np.stack([A[:, [i, i, j], [i, j, j]].T for (i, j) in _BARS]) for A in (K0e, Me)])
    G = np.ascontiguousarray(Ge[:, pz[:, None], py[None, :]].reshape(ne, 16).T)
    # rebuild and compare: anything outside the structure (couplings, unequal planes) → None
    for A, k in ((K0e, 0), (KGe, 1), (Me, 2)):
        R = np.zeros_like(A)
        P4 = np.zeros((ne, 4, 4))
        P4[:, iu, ju] = plane[k].T
        P4[:, ju, iu] = plane[k].T
        R[:, py[:, None], py[None, :]] = P4
        R[:, pz[:, None], pz[None, :]] = P4 * np.outer(sz, sz)
        if k != 1:
            b = bars[0 if k == 0 else 1]
            for m, (i, j) in enumerate(_BARS):
                R[:, i, i], R[:, i, j], R[:, j, i], R[:, j, j] = b[m, 0], b[m, 1], b[m, 1], b[m, 2]
        if not np.array_equal(R, A):
            return None
    RG = np.zeros_like(Ge)
    blk = G.T.reshape(ne, 4, 4)
    RG[:, pz[:, None], py[None, :]] = blk
    RG[:, py[:, None], pz[None, :]] = -np.transpose(blk, (0, 2, 1))
    if not np.array_equal(RG, Ge):
        return None
    return np.ascontiguousarray(plane), np.ascontiguousarray(bars), G


def lanes_data(Tb, dmis, EAL, Pfix, plane, bars, G):
    """The element data of :func:`element_pass_lanes`, (nch, NROW, LANES) flattened: the elements
    in chunks of LANES (the last padded with zeros), rows as in :data:`.lanes_gen.ROWS`: Tb
    (36,ne), dmis (12,ne), EA/L, the fixed axial force Pfix (ne,; empty: 0) and the compact data
    plane, bars, G of :func:`compact_element_data`."""
    ne = Tb.shape[1]
    nch = (ne + LANES - 1) // LANES
    rows = np.zeros((NROW, nch * LANES))
    R = lanes_gen.ROWS
    parts = {"T": Tb, "dmis": dmis, "EAL": EAL[None], "K": plane[0], "KG": plane[1], "M": plane[2],
             "BK": bars[0].reshape(6, ne), "BM": bars[1].reshape(6, ne), "G": G}
    if Pfix.shape[0] == ne:
        parts["Pfix"] = Pfix[None]
    for name, x in parts.items():
        r0, nr = R[name]
        rows[r0:r0 + nr, :ne] = x
    return np.ascontiguousarray(rows.reshape(NROW, nch, LANES).transpose(1, 0, 2)).reshape(-1)


@njit(cache=True)
def _scatter_lanes(out, ne, f, fm, P):
    """f[6 e + c] += out[e // LANES, c, e % LANES] (out flat), fm (unless empty) the same from rows
    12–23, element after element (the order of :func:`_scatter_add`); P[e] from row 24."""
    inertia = fm.shape[0] > 0
    for e in range(ne):
        w = NOUT * LANES * (e // LANES) + e % LANES
        o = 6 * e
        for c in range(12):
            f[o + c] += out[w + LANES * c]
        if inertia:
            for c in range(12):
                fm[o + c] += out[w + LANES * (12 + c)]
        P[e] = out[w + LANES * (NOUT - 1)]


@njit(cache=True)
def element_pass_lanes(qf, vf, af, geo, lanes, ray_a, ray_b, f, fm, P):
    """:func:`element_pass` with dyn (and inertia if af is not empty) from the element data
    ``lanes`` of :func:`lanes_data`: f += Σ Tᵀ[(K₀ + P K_G) d + (αM + βK₀) ḋ + Ω G ḋ],
    fm += Σ Tᵀ M T a, P (ne,) the axial force. The law written out over lanes (module
    :mod:`.lanes_gen`); the same operations as the sweeps of :func:`element_pass`'s compact
    predecessor, bit for bit."""
    element_pass_lanes_into(qf, vf, af, geo, lanes, ray_a, ray_b, f, fm, P, np.empty(lanes_out_size(lanes)))


@njit(cache=True)
def lanes_out_size(lanes):
    """The size of the lane kernel's output (its scratch) for the element data ``lanes``."""
    return lanes.shape[0] // NROW * NOUT


@njit(cache=True)
def element_pass_lanes_into(qf, vf, af, geo, lanes, ray_a, ray_b, f, fm, P, out):
    """:func:`element_pass_lanes` with the lane kernel's output in ``out`` (the caller's
    scratch, :func:`lanes_out_size`; every entry the scatter reads is written first)."""
    ne = P.shape[0]
    element_lanes(np.ascontiguousarray(qf), np.ascontiguousarray(vf), np.ascontiguousarray(af), geo, lanes, ne,
                  ray_a, ray_b, out)
    _scatter_lanes(out, ne, f, fm if af.shape[0] > 0 else fm[:0], P)


@njit(cache=True)
def dynamic_element_pass(qf, vf, af, geo, Pfix, Tb, dmis, EAL, rp, col, ev, grp, gcol, gv, lanes,
                         ray_a, ray_b, f, fm, P):
    """The element forces of a dynamic residual: :func:`element_pass_lanes` when the model
    has lane data (lanes with chunks), else :func:`element_pass`."""
    dynamic_element_pass_into(qf, vf, af, geo, Pfix, Tb, dmis, EAL, rp, col, ev, grp, gcol, gv, lanes, ray_a, ray_b,
                              f, fm, P, np.empty(lanes_out_size(lanes)))


@njit(cache=True)
def dynamic_element_pass_into(qf, vf, af, geo, Pfix, Tb, dmis, EAL, rp, col, ev, grp, gcol, gv, lanes,
                              ray_a, ray_b, f, fm, P, out):
    """:func:`dynamic_element_pass` with the lane kernel's scratch ``out`` from the caller."""
    if lanes.shape[0] > 0:
        element_pass_lanes_into(qf, vf, af, geo, lanes, ray_a, ray_b, f, fm, P, out)
    else:
        element_pass(qf, vf, af, True, 1.0, geo, Pfix, Tb, dmis, EAL, rp, col, ev, grp, gcol, gv, ray_a, ray_b,
                     f, fm, P)


@njit(cache=True)
def dynamic_forces(qf, vf, af, md):
    """Both passes of a dynamic residual at full qf, vf (af empty: no inertia) of the model
    ``md`` (:class:`ResidualData`): the full force f, inertia M a (empty without af), element
    axial forces P, and the contact force (nc,4) and normal force (nc,) at the contact nodes."""
    f, fm, P, out, act, xn = forces_scratch(md, qf.shape[0], af.shape[0] > 0)
    fc = np.empty((md.cidx.shape[0], 4))
    Fn = np.empty(md.cidx.shape[0])
    dynamic_forces_into(qf, vf, af, md, f, fm, P, fc, Fn, out, act, xn)
    return f, fm, P, fc, Fn


@njit(cache=True)
def forces_workspace(md, nf, inertia):
    """The arrays :func:`dynamic_forces_into` and :func:`reduced_forces_into` work in, for the
    model ``md`` with nf DOFs: f, fm (nf,; fm empty without inertia), P (ne,), the lane kernel's
    scratch, the contact sweep's (:func:`.contact.contact_pass_into`) and the contact slot of
    each node (:func:`contact_slots`). A caller that evaluates many residuals allocates them
    once (every allocation per residual costs, and fresh memory is cold in the cache)."""
    f, fm, P, out, act, xn = forces_scratch(md, nf, inertia)
    ridx, nodek = run_index(md.runs, nf)
    return f, fm, P, out, act, xn, contact_slots(md.cidx, nf // 6), ridx, nodek


@njit(cache=True)
def forces_scratch(md, nf, inertia):
    """The scratch of :func:`dynamic_forces_into` (the first six arrays of
    :func:`forces_workspace`, without the index maps only :func:`reduced_forces_into` reads)."""
    nc = md.cidx.shape[0]
    return (np.empty(nf), np.empty(nf if inertia else 0), np.empty(md.Tb.shape[1]),
            np.empty(lanes_out_size(md.lanes)), np.empty(nc, np.int64), np.empty((3, nc)))


@njit(cache=True)
def run_index(runs, nf):
    """From the runs of free DOFs (:func:`free_runs`): the reduced index of each of the nf DOFs
    (−1 fixed), and per node the reduced index of its first DOF where all six are free and
    consecutive there (−1 elsewhere)."""
    ridx = np.full(nf, -1, np.int64)
    for r in range(runs.shape[0]):
        k0, i0, ln = runs[r, 0], runs[r, 1], runs[r, 2]
        for j in range(ln):
            ridx[i0 + j] = k0 + j
    nodek = np.full(nf // 6, -1, np.int64)
    for n in range(nf // 6):
        k = ridx[6 * n]
        ok = k >= 0
        for c in range(1, 6):
            ok = ok and ridx[6 * n + c] == k + c
        if ok:
            nodek[n] = k
    return ridx, nodek


@njit(cache=True)
def contact_slots(cidx, nn):
    """slot (nn,): m where node cidx[m] is, −1 at the other nodes; empty unless cidx is strictly
    increasing and within the nn nodes (then :func:`reduced_forces_into` takes the general path:
    a node listed twice takes the law twice there)."""
    slot = np.full(nn, -1, np.int64)
    for m in range(cidx.shape[0]):
        if cidx[m] < 0 or cidx[m] >= nn or (m > 0 and cidx[m] <= cidx[m - 1]):
            return np.empty(0, np.int64)
        slot[cidx[m]] = m
    return slot


@njit(cache=True)
def reduced_forces_into(qf, vf, af, md, pa, g, Ma, fc, Fn, ws):
    """The reduced force g = f − gravity − loads + M_fp a_p and M a (n,) of the dynamic residual
    at full qf, vf, af (with inertia) of the model ``md``, with the contact force fc (nc,4) and
    F_n (nc,): :func:`dynamic_forces_into` then :func:`reduce_forces`, the same operations on
    every entry in the same order, at the free DOFs of ``md.runs``. ``ws``:
    :func:`forces_workspace` with inertia.

    Where the model has lane data and no springs, drag or point masses (and its contact nodes
    are strictly increasing), without the full vectors f, fm: each node's entries are summed
    once, from the lane kernel's output, in the order the scatter and the node pass add them
    (+0.0, then the element before, the element after, − contact, − unbalance), then gravity
    and loads are taken off and the result stored at its reduced index. That is one pass
    instead of zeroing f and fm, the scatter's, the node pass's and the reduction's."""
    f, fm, P, out, act, xn, slot, ridx, nodek = ws
    nf = qf.shape[0]
    nn = nf // 6
    me = md.me
    if not (md.lanes.shape[0] > 0 and md.sdof.shape[0] == 0 and md.dcoef.shape[0] == 0 and md.bnode.shape[0] == 0
            and slot.shape[0] == nn and (me.shape[0] == 0 or me.shape[0] == nn) and af.shape[0] == nf
            and ridx.shape[0] == nf and nf == 6 * nn):
        dynamic_forces_into(qf, vf, af, md, f, fm, P, fc, Fn, out, act, xn)
        reduce_forces(f, fm, md.grav, md.loads, md.Mfp, pa, md.runs, g, Ma)
        return
    ne = md.Tb.shape[1]
    element_lanes(qf, vf, af, md.geo, md.lanes, ne, md.ray_a, md.ray_b, out)
    contact_law_into(qf, vf, md.cidx, md.cpar, fc, Fn, act, xn)
    grav, loads = md.grav, md.loads
    # the unbalance first, in a sweep of its own (a libm call inside the assembly loop below
    # would spill its registers at every node), into entries 1, 2 of each node of f (which this
    # path does not use otherwise)
    for j in range(me.shape[0]):
        if me[j] != 0.0:
            fv, fw, _, _, _, _ = unbalance_node(qf[6 * j + 3], vf[6 * j + 3], me[j], md.ub[j])
            f[6 * j + 1] = fv
            f[6 * j + 2] = fw
    unb = me.shape[0] > 0
    for j in range(nn):
        o = 6 * j
        f0 = f1 = f2 = f3 = f4 = f5 = 0.0
        m0 = m1 = m2 = m3 = m4 = m5 = 0.0
        if j >= 1:                     # the element before: its rows 6–11 (scatter order)
            w = NOUT * LANES * ((j - 1) // LANES) + (j - 1) % LANES
            f0 += out[w + LANES * 6]
            f1 += out[w + LANES * 7]
            f2 += out[w + LANES * 8]
            f3 += out[w + LANES * 9]
            f4 += out[w + LANES * 10]
            f5 += out[w + LANES * 11]
            m0 += out[w + LANES * 18]
            m1 += out[w + LANES * 19]
            m2 += out[w + LANES * 20]
            m3 += out[w + LANES * 21]
            m4 += out[w + LANES * 22]
            m5 += out[w + LANES * 23]
        if j < ne:                     # the element after: its rows 0–5
            w = NOUT * LANES * (j // LANES) + j % LANES
            f0 += out[w]
            f1 += out[w + LANES * 1]
            f2 += out[w + LANES * 2]
            f3 += out[w + LANES * 3]
            f4 += out[w + LANES * 4]
            f5 += out[w + LANES * 5]
            m0 += out[w + LANES * 12]
            m1 += out[w + LANES * 13]
            m2 += out[w + LANES * 14]
            m3 += out[w + LANES * 15]
            m4 += out[w + LANES * 16]
            m5 += out[w + LANES * 17]
        m = slot[j]
        if m >= 0:
            f0 -= fc[m, 0]
            f1 -= fc[m, 1]
            f2 -= fc[m, 2]
            f3 -= fc[m, 3]
        if unb and me[j] != 0.0:
            f1 -= f[o + 1]
            f2 -= f[o + 2]
        # g = f − gravity − loads, M a, at the reduced index of each free DOF (the runs')
        kb = nodek[j]
        if kb >= 0:                    # all six free, consecutive: no index per DOF
            g[kb + 0] = f0 - grav[o + 0] - loads[o + 0]
            g[kb + 1] = f1 - grav[o + 1] - loads[o + 1]
            g[kb + 2] = f2 - grav[o + 2] - loads[o + 2]
            g[kb + 3] = f3 - grav[o + 3] - loads[o + 3]
            g[kb + 4] = f4 - grav[o + 4] - loads[o + 4]
            g[kb + 5] = f5 - grav[o + 5] - loads[o + 5]
            Ma[kb + 0] = m0
            Ma[kb + 1] = m1
            Ma[kb + 2] = m2
            Ma[kb + 3] = m3
            Ma[kb + 4] = m4
            Ma[kb + 5] = m5
        else:
            k = ridx[o + 0]
            if k >= 0:
                g[k] = f0 - grav[o + 0] - loads[o + 0]
                Ma[k] = m0
            k = ridx[o + 1]
            if k >= 0:
                g[k] = f1 - grav[o + 1] - loads[o + 1]
                Ma[k] = m1
            k = ridx[o + 2]
            if k >= 0:
                g[k] = f2 - grav[o + 2] - loads[o + 2]
                Ma[k] = m2
            k = ridx[o + 3]
            if k >= 0:
                g[k] = f3 - grav[o + 3] - loads[o + 3]
                Ma[k] = m3
            k = ridx[o + 4]
            if k >= 0:
                g[k] = f4 - grav[o + 4] - loads[o + 4]
                Ma[k] = m4
            k = ridx[o + 5]
            if k >= 0:
                g[k] = f5 - grav[o + 5] - loads[o + 5]
                Ma[k] = m5
    n = g.shape[0]
    for p in range(pa.shape[0]):       # as reduce_forces: after the whole force
        if pa[p] != 0.0:
            for k in range(n):
                g[k] += md.Mfp[p, k] * pa[p]


@njit(cache=True)
def dynamic_forces_into(qf, vf, af, md, f, fm, P, fc, Fn, out, act, xn):
    """:func:`dynamic_forces` into the caller's arrays (:func:`forces_workspace`; fc (nc,4), Fn
    (nc,)): f and fm are zeroed here, then both passes add into them."""
    f[:] = 0.0
    fm[:] = 0.0
    dynamic_element_pass_into(qf, vf, af, md.geo, md.Pfix, md.Tb, md.dmis, md.EAL, md.rp, md.col, md.ev, md.grp,
                              md.gcol, md.gv, md.lanes, md.ray_a, md.ray_b, f, fm, P, out)
    node_pass_into(qf, vf, af, True, f, fm, md.cidx, md.cpar, md.me, md.ub, md.dcoef, md.sdof, md.sk, md.bnode, md.bM,
                   md.bG, md.ray_a, md.ray_b, fc, Fn, act, xn)


@njit(cache=True)
def node_pass(qf, vf, af, dyn, f, fm, cidx, cpar, me, ub, dcoef, sdof, sk, bnode, bM, bG, ray_a, ray_b,
              fc, Fn):
    """Node forces into full vectors: f += springs − contact, and with dyn the Rayleigh and
    gyroscopic forces of point masses, − unbalance, − drag; fm += point-mass inertia.
    fc (nc,4) and Fn (nc,) receive the contact force and normal force at the contact nodes."""
    nc = cidx.shape[0]
    node_pass_into(qf, vf, af, dyn, f, fm, cidx, cpar, me, ub, dcoef, sdof, sk, bnode, bM, bG, ray_a, ray_b, fc, Fn,
                   np.empty(nc, np.int64), np.empty((3, nc)))


@njit(cache=True)
def node_pass_into(qf, vf, af, dyn, f, fm, cidx, cpar, me, ub, dcoef, sdof, sk, bnode, bM, bG, ray_a, ray_b,
                   fc, Fn, act, xn):
    """:func:`node_pass` with the contact sweep's scratch act (nc,), xn (3,nc) from the caller."""
    contact_pass_into(qf, vf, cidx, cpar, fc, Fn, f, act, xn)
    for m in range(sdof.shape[0]):
        i = sdof[m]
        f[i] += sk[m] * qf[i]
        if dyn:
            f[i] += ray_b * sk[m] * vf[i]
    if not dyn:
        return
    for n in range(me.shape[0]):
        if me[n] != 0.0:
            o = 6 * n
            fv, fw, _, _, _, _ = unbalance_node(qf[o + 3], vf[o + 3], me[n], ub[n])
            f[o + 1] -= fv
            f[o + 2] -= fw
    for n in range(dcoef.shape[0]):
        if dcoef[n] != 0.0:
            o = 6 * n
            fv, fw, _, _, _ = drag_node(vf[o + 1], vf[o + 2], dcoef[n], _DRAG_V_REG)
            f[o + 1] -= fv
            f[o + 2] -= fw
    inertia = af.shape[0] > 0
    for m in range(bnode.shape[0]):
        o = 6 * bnode[m]
        w = vf[o + 3]
        for i in range(6):
            s = 0.0
            for j in range(6):
                s += (ray_a * bM[m, i, j] + w * bG[m, i, j]) * vf[o + j]
            f[o + i] += s
            if inertia:
                s = 0.0
                for j in range(6):
                    s += bM[m, i, j] * af[o + j]
                fm[o + i] += s


@njit(cache=True)
def contact_forces(qf, vf, cidx, cpar):
    """Wall contact on the string at the nodes cidx, no Jacobians: f (nc,4), F_n (nc,)."""
    nc = cidx.shape[0]
    fc = np.zeros((nc, 4))
    Fn = np.zeros(nc)
    contact_pass(qf, vf, cidx, cpar, fc, Fn, np.zeros(qf.shape[0]))
    return fc, Fn


@njit(cache=True)
def _copy_run(src, k0, dst, i0, ln):
    """dst[i0:i0 + ln] = src[k0:k0 + ln] as a loop over the two views: it vectorizes, and costs
    less than half of numba's slice assignment (which checks for overlap and indexes generically)."""
    s = src[k0:k0 + ln]
    d = dst[i0:i0 + ln]
    for j in range(ln):
        d[j] = s[j]


@njit(cache=True)
def expand_free(q, v, a, runs, pdof, pq, pv, qf, vf, af):
    """Full vectors from the free DOFs: qf, vf (and af unless empty) take q, v, a at the free
    DOFs (``runs``: :func:`free_runs`) and the prescribed values pq, pv at ``pdof`` (their
    acceleration stays 0 here: it enters the residual through M_fp a_p, see
    :func:`reduce_forces`). Copies per run (:func:`_copy_run`): they vectorize, an indexed loop
    does not. The fixed DOFs between the runs are set to 0 here, so qf, vf, af may come
    uninitialized."""
    inertia = af.shape[0] > 0
    end = 0                          # the end of the last run: fixed DOFs up to the next one
    for r in range(runs.shape[0]):
        k0, i0, ln = runs[r, 0], runs[r, 1], runs[r, 2]
        for i in range(end, i0):
            qf[i] = 0.0
            vf[i] = 0.0
        _copy_run(q, k0, qf, i0, ln)
        _copy_run(v, k0, vf, i0, ln)
        if inertia:
            for i in range(end, i0):
                af[i] = 0.0
            _copy_run(a, k0, af, i0, ln)
        end = i0 + ln
    for i in range(end, qf.shape[0]):
        qf[i] = 0.0
        vf[i] = 0.0
        if inertia:
            af[i] = 0.0
    for p in range(pdof.shape[0]):
        qf[pdof[p]] = pq[p]
        vf[pdof[p]] = pv[p]


@njit(cache=True)
def _free_force(f, grav, loads, r):
    """r = f − grav − loads over contiguous views (a loop LLVM vectorizes)."""
    for j in range(r.shape[0]):
        r[j] = f[j] - grav[j] - loads[j]


@njit(cache=True)
def reduce_forces(f, fm, grav, loads, Mfp, pa, runs, r, ma):
    """The reduced residual r = f − gravity − loads + M_fp a_p at the free DOFs (``runs``:
    :func:`free_runs`), and M a (ma, unless empty) from the full inertia fm."""
    inertia = ma.shape[0] > 0
    for m in range(runs.shape[0]):
        k0, i0, ln = runs[m, 0], runs[m, 1], runs[m, 2]
        _free_force(f[i0:i0 + ln], grav[i0:i0 + ln], loads[i0:i0 + ln], r[k0:k0 + ln])
        if inertia:
            ma[k0:k0 + ln] = fm[i0:i0 + ln]
    n = r.shape[0]
    for p in range(pa.shape[0]):
        if pa[p] != 0.0:           # a prescribed DOF at constant speed couples nothing
            for k in range(n):
                r[k] += Mfp[p, k] * pa[p]


@njit(cache=True)
def residual_kernel(q, v, a, free, pdof, pq, pv, pa, md):
    """Reduced residual r (n,) and, if a is given, M a (n,), from the free DOFs q, v, a of the
    model ``md`` (:class:`ResidualData`).

    Expands to full vectors (prescribed DOFs ``pdof`` at pq, pv), runs both passes, takes off
    gravity and loads, adds the mass coupling M_fp a_p (``Mfp`` (np,n) dense columns).
    Returns r, M a (empty without a), the full q and v, the element axial forces P, and the
    contact force (nc,4) and normal force (nc,) at the contact nodes.
    """
    nf = md.grav.shape[0]
    n = free.shape[0]
    inertia = a.shape[0] > 0
    qf, vf = np.empty(nf), np.empty(nf)          # every entry set by expand_free
    af = np.empty(nf if inertia else 0)
    expand_free(q, v, a, md.runs, pdof, pq, pv, qf, vf, af)
    f, fm, P, fc, Fn = dynamic_forces(qf, vf, af, md)
    r = np.empty(n)
    ma = np.empty(n if inertia else 0)
    reduce_forces(f, fm, md.grav, md.loads, md.Mfp, pa, md.runs, r, ma)
    return r, ma, qf, vf, P, fc, Fn
