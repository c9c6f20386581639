"""Compiled tangent of the FE model's state-dependent terms: K = ∂r/∂q and C = ∂r/∂v.

:func:`tangent_kernel` adds, to the reduced CSR data arrays kd (entries of K: N/m, N/rad, N·m/m,
N·m/rad by DOF pair) and cd (entries of C: the same per second, N·s/m ...) through the element
and node ``slots``, or, with ``blocks``, cK·K + cC·C to the node blocks D, L, U of the
block-tridiagonal iteration matrix (cK dimensionless, cC in 1/s: the integrator's weights), the
parts that change with the state:

- elements: the geometric stiffness P·K_G (P axial force, N) and, for ``geo`` 1, (K_G d) ⊗ ∂P/∂q;
  the gyroscopic Ω·G (Ω element mean spin, rad/s) and (G v) ⊗ ∂Ω/∂v;
- nodes: − the wall contact and friction Jacobians (:func:`.contact.contact_node`, the C part
  only with ``dyn``), − the unbalance (:func:`.loads.unbalance_node`), − the fluid drag
  (:func:`.loads.drag_node`), the point masses' gyroscopic blocks.

The data layout (chord-frame matrices on their nonzero pattern, ``Tb``, ``slots``, ``cpar``)
is :mod:`.kernels`'; the element and node loops here reuse its sweeps. SI units throughout.

In the block path an element whose 12 DOFs are all free adds its entries row by row, six at a
time as LLVM vectors (:func:`_tangent_row6`, built from :mod:`..integrators.linalg`'s helpers):
per entry the multiplications and additions of the plain loop, in the same order and without
FMA, hence the same bits (tests/fem/test_tangent_bits.py); the others take the masked 12×12
loop. numba caches per file: after editing ``kernels.py``, ``contact.py``, ``loads.py`` or
``linalg.py``, clear this module's cache too.
"""
from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

from ..integrators.linalg import _I32, _bcast, _c_f64, _lanes, _load6, _ptr, _store6, _zero6
from .contact import contact_node
from .kernels import _DRAG_V_REG, _chord_state, _gather, _rotate, _rows
from .loads import drag_node, unbalance_node


@njit(cache=True)
def _flush_elem(blocks, kd, cd, es, e, Xk, Xc, fr, D, L, U, cK, cC):
    """Add element e's 12×12 parts Xk (to K) and Xc (to C): to the CSR data kd, cd through the
    slots es, or, with ``blocks``, cK Xk + cC Xc to the node blocks D, L, U (fixed DOFs, fr 0,
    left out)."""
    base = e * 144
    if not blocks:
        for i in range(12):
            for j in range(12):
                kd[es[base + i * 12 + j]] += Xk[i, j]
                cd[es[base + i * 12 + j]] += Xc[i, j]
        return
    o = 6 * e
    for i in range(12):
        if fr[o + i] == 0:
            continue
        for j in range(12):
            if fr[o + j] == 0:
                continue
            val = cK * Xk[i, j] + cC * Xc[i, j]
            if i < 6:
                if j < 6:
                    D[e, i, j] += val
                else:
                    U[e, i, j - 6] += val
            elif j < 6:
                L[e, i - 6, j] += val
            else:
                D[e + 1, i - 6, j - 6] += val


@njit(cache=True)
def _flush_node(blocks, kd, cd, ns, n, Xk, Xc, fr, D, cK, cC):
    """Add node n's 6×6 parts Xk, Xc, as :func:`_flush_elem`."""
    base = n * 36
    o = 6 * n
    for i in range(6):
        for j in range(6):
            if Xk[i, j] == 0.0 and Xc[i, j] == 0.0:
                continue
            if not blocks:
                kd[ns[base + i * 6 + j]] += Xk[i, j]
                cd[ns[base + i * 6 + j]] += Xc[i, j]
            elif fr[o + i] != 0 and fr[o + j] != 0:
                D[n, i, j] += cK * Xk[i, j] + cC * Xc[i, j]


@njit(cache=True)
def _all_free(fr, o):
    """Whether the 12 DOFs from o on are all free (fr ≠ 0)."""
    for i in range(12):
        if fr[o + i] == 0:
            return False
    return True


def _row_variant(geo, dyn):
    """(geo, dyn) of :func:`_tangent_row6` as compile-time constants (None: not literal)."""
    if not (isinstance(geo, types.IntegerLiteral) and isinstance(dyn, types.BooleanLiteral)):
        return None
    return geo.literal_value, dyn.literal_value


@intrinsic
def _tangent_row6(typingctx, B, ib, KG, ik, Gm, ig, ar, ia, Pe, gi, spe, vdi, cK, cC, geo, dyn):
    """B[ib : ib+6] += cK·vk + cC·vc, six entries of one row of an element's node block, as
    6-wide vectors (one <4 x double>, one <2 x double>; :mod:`..integrators.linalg`): per entry c

        vk = Pe·KG[ik+c] (+ gi·ar[ia+c] for geo 1; 0.0 for geo 0),
        vc = spe·Gm[ig+c] (+ vdi on entry 3; 0.0 without dyn),

    the very multiplications and additions of the scalar loop in the same order (lanes are
    independent, no fast-math flags: no FMA contraction; vdi is added to lane 3 alone, so the
    other lanes do not get a +0.0 that would turn a −0.0 into +0.0), hence the same bits.
    geo (0, 1, 2) and dyn are literals: one straight-line variant each."""
    var = _row_variant(geo, dyn)
    if var is None or not _c_f64(B, KG, Gm, ar):
        return None
    g_, d_ = var
    sig = types.void(B, types.intp, KG, types.intp, Gm, types.intp, ar, types.intp, types.float64, types.float64,
                     types.float64, types.float64, types.float64, types.float64, geo, dyn)

    def codegen(context, builder, signature, args):
        b, ib_, kg, ik_, gm, ig_, a, ia_, pe, g, sp, vdi_, ck, cc, _, _ = args
        pb = _ptr(context, builder, B, b)
        if g_ == 0:
            vk = _zero6()
        else:
            vk = _lanes(builder.fmul, _bcast(builder, pe), _load6(builder, _ptr(context, builder, KG, kg), ik_))
            if g_ == 1:
                vk = _lanes(builder.fadd, vk, _lanes(builder.fmul, _bcast(builder, g),
                                                     _load6(builder, _ptr(context, builder, ar, a), ia_)))
        if d_:
            vc = _lanes(builder.fmul, _bcast(builder, sp), _load6(builder, _ptr(context, builder, Gm, gm), ig_))
            three = ir.Constant(_I32, 3)
            v3 = builder.fadd(builder.extract_element(vc[0], three), vdi_)
            vc = (builder.insert_element(vc[0], v3, three), vc[1])
        else:
            vc = _zero6()
        val = _lanes(builder.fadd, _lanes(builder.fmul, _bcast(builder, ck), vk),
                     _lanes(builder.fmul, _bcast(builder, cc), vc))
        _store6(builder, pb, ib_, _lanes(builder.fadd, _load6(builder, pb, ib_), val))
        return context.get_dummy_value()

    return sig, codegen


@njit(cache=True, inline="always")
def _element_rows(e, Pe, spe, g, vd, KG, Gm, ar, geo, dyn, cK, cC, D, L, U):
    """Element e's 144 entries cK K + cC C added to its four node blocks D[e], U[e], L[e],
    D[e+1] (all DOFs free), row by row (:func:`_tangent_row6`, geo and dyn literal). Each block
    entry gets one addition per element, so the order of rows and blocks within an element does
    not change any sum. KG, Gm (ne·144,), ar (ne·12,): K_G and G in node frames and ∂P/∂q, flat."""
    for i in range(12):
        gi = g[i, e] if geo == 1 else 0.0
        vdi = 0.5 * vd[i, e] if dyn else 0.0
        k = 144 * e + 12 * i
        a = 12 * e
        if i < 6:
            b0, bl, b1, br = D, 36 * e + 6 * i, U, 36 * e + 6 * i
        else:
            b0, bl, b1, br = L, 36 * e + 6 * (i - 6), D, 36 * (e + 1) + 6 * (i - 6)
        _tangent_row6(b0, bl, KG, k, Gm, k, ar, a, Pe, gi, spe, vdi, cK, cC, geo, dyn)
        _tangent_row6(b1, br, KG, k + 6, Gm, k + 6, ar, a + 6, Pe, gi, spe, vdi, cK, cC, geo, dyn)


@njit(cache=True, inline="always")
def _element_free(e, Pe, spe, g, vd, KG, Gm, ar, geo, dyn, cK, cC, D, L, U):
    """:func:`_element_rows` with geo and dyn as literals (dyn False only with geo ≠ 0)."""
    if geo == 1:
        if dyn:
            _element_rows(e, Pe, spe, g, vd, KG, Gm, ar, 1, True, cK, cC, D, L, U)
        else:
            _element_rows(e, Pe, spe, g, vd, KG, Gm, ar, 1, False, cK, cC, D, L, U)
    elif geo == 2:
        if dyn:
            _element_rows(e, Pe, spe, g, vd, KG, Gm, ar, 2, True, cK, cC, D, L, U)
        else:
            _element_rows(e, Pe, spe, g, vd, KG, Gm, ar, 2, False, cK, cC, D, L, U)
    else:
        _element_rows(e, Pe, spe, g, vd, KG, Gm, ar, 0, True, cK, cC, D, L, U)


@njit(cache=True)
def _tangent_nodes(qf, vf, dyn, ns, kd, cd, cidx, cpar, me, ub, dcoef, bnode, bG, blocks, fr, D, cK, cC):
    """The node terms of :func:`tangent_kernel`: − the contact and friction Jacobians (Jv only
    with dyn), − unbalance, − drag, point-mass gyroscopics.

    Each entry the laws set goes straight into its block (or CSR slot) as :func:`_flush_node`
    adds it: left out where its K and C parts are both zero or a DOF is fixed, else
    cK K + cC C added. Written out in loops without calls (the 6×6 temporaries swept entry by
    entry, or a helper per entry, cost more than the laws: a call with arrays brings their
    reference counts) and with the branch on ``blocks`` outside the entries' loops."""
    fq = np.empty(4)
    jq = np.empty((4, 4))
    jv = np.empty((4, 4))
    zv = np.full((4, 4), -0.0)       # −(−0.0) = +0.0: the C part without dyn, as before
    jc = jv if dyn else zv
    for m in range(cidx.shape[0]):
        nd = cidx[m]
        o = 6 * nd
        Fn = contact_node(qf[o + 1], qf[o + 2], vf[o], vf[o + 1], vf[o + 2], vf[o + 3], cpar[m, 0], cpar[m, 1],
                          cpar[m, 2], cpar[m, 3], cpar[m, 4], cpar[m, 5], cpar[m, 6], cpar[m, 7], cpar[m, 8],
                          cpar[m, 9] if cpar.shape[1] > 9 else 0.0, fq, jq, jv, True)
        if not Fn > 0.0:
            continue
        if blocks:
            for i in range(4):
                for j in range(4):
                    xk = -jq[i, j]
                    xc = -jc[i, j]
                    if (xk != 0.0 or xc != 0.0) and fr[o + i] != 0 and fr[o + j] != 0:
                        D[nd, i, j] += cK * xk + cC * xc
        else:
            for i in range(4):
                for j in range(4):
                    xk = -jq[i, j]
                    xc = -jc[i, j]
                    if xk != 0.0 or xc != 0.0:
                        sl = ns[nd * 36 + i * 6 + j]
                        kd[sl] += xk
                        cd[sl] += xc
    if not dyn:
        return
    for n in range(me.shape[0]):     # unbalance: entries (1, 3) and (2, 3)
        if me[n] != 0.0:
            o = 6 * n
            _, _, tv, tw, wv, ww = unbalance_node(qf[o + 3], vf[o + 3], me[n], ub[n])
            for i in range(1, 3):
                xk = -tv if i == 1 else -tw
                xc = -wv if i == 1 else -ww
                if not (xk != 0.0 or xc != 0.0):
                    continue
                if not blocks:
                    sl = ns[n * 36 + i * 6 + 3]
                    kd[sl] += xk
                    cd[sl] += xc
                elif fr[o + i] != 0 and fr[o + 3] != 0:
                    D[n, i, 3] += cK * xk + cC * xc
    for n in range(dcoef.shape[0]):   # drag: C entries (1, 1), (1, 2), (2, 1), (2, 2)
        if dcoef[n] != 0.0:
            o = 6 * n
            _, _, j11, j12, j22 = drag_node(vf[o + 1], vf[o + 2], dcoef[n], _DRAG_V_REG)
            for i in range(1, 3):
                for j in range(1, 3):
                    xc = -j11 if i + j == 2 else (-j22 if i + j == 4 else -j12)
                    if not xc != 0.0:
                        continue
                    if not blocks:       # the zero K part added too, as _flush_node adds it (−0.0 → +0.0)
                        sl = ns[n * 36 + i * 6 + j]
                        kd[sl] += 0.0
                        cd[sl] += xc
                    elif fr[o + i] != 0 and fr[o + j] != 0:
                        D[n, i, j] += cK * 0.0 + cC * xc
    Nk = np.zeros((6, 6))
    Nc = np.empty((6, 6))     # every entry set per node below
    for m in range(bnode.shape[0]):
        nd = bnode[m]
        o = 6 * nd
        w = vf[o + 3]
        for i in range(6):
            s = 0.0
            for j in range(6):
                Nc[i, j] = w * bG[m, i, j]
                s += bG[m, i, j] * vf[o + j]
            Nc[i, 3] += s
        _flush_node(blocks, kd, cd, ns, nd, Nk, Nc, fr, D, cK, cC)


@njit(cache=True)
def tangent_kernel(qf, vf, dyn, scale, geo, Pfix, Tb, dmis, EAL, rp, col, ev, grp, gcol, gv, KGn, Gn, axial_row,
                   es, ns, kd, cd, cidx, cpar, me, ub, dcoef, bnode, bG, blocks, fr, D, L, U, cK, cC):
    """Add the state-dependent parts of K = ∂r/∂q and (with dyn) C = ∂r/∂v to CSR data kd, cd,
    or, with ``blocks``, cK K + cC C to the node blocks D, L, U of a block-tridiagonal matrix
    (fixed DOFs, fr = 0, left out; kd, cd unused).

    Elements: P K_G and, for geo 1, (K_G d) ⊗ ∂P/∂q; Ω G and (G v) ⊗ ∂Ω/∂v. Nodes: − the
    contact and friction Jacobians (Jv only with dyn), − unbalance, − drag, point-mass gyroscopics.
    P: geo as in :func:`element_pass`. Returns P (ne,).
    """
    ne = Tb.shape[1]
    xe = np.empty((12, ne))
    d = np.empty((12, ne))
    gc = np.empty((12, ne))
    g = np.empty((12, ne))
    P = np.empty(ne)
    _chord_state(qf, Tb, EAL, Pfix, geo, xe, d, P)
    if geo != 0:
        for i in range(12):
            for e in range(ne):
                d[i, e] += scale * dmis[i, e]
        _rows(rp, col, ev[1], d, gc, False)
        _rotate(Tb, gc, g, True)           # g = K_G d in node frames
    Xk = np.empty((12, 12))
    Xc = np.empty((12, 12))
    if dyn:
        vd = np.empty((12, ne))      # G v in node frames
        sp = np.empty(ne)            # element mean spin
        _gather(vf, xe)
        for e in range(ne):
            sp[e] = 0.5 * (xe[3, e] + xe[9, e])
        _rotate(Tb, xe, gc, False)
        _rows(grp, gcol, gv, gc, vd, False)
        _rotate(Tb, vd, gc, True)
        vd[:, :] = gc
    if geo != 0 or dyn:
        if not dyn:
            vd, sp = d, P             # unread without dyn
        KG, Gm, ar = KGn.reshape(-1), Gn.reshape(-1), axial_row.reshape(-1)
        Df, Lf, Uf = D.reshape(-1), L.reshape(-1), U.reshape(-1)
        for e in range(ne):    # in element order: D[e] gets element e − 1's part, then e's
            if blocks and _all_free(fr, 6 * e):   # straight into the four node blocks
                _element_free(e, P[e], sp[e], g, vd, KG, Gm, ar, geo, dyn, cK, cC, Df, Lf, Uf)
                continue
            for i in range(12):
                for j in range(12):
                    vk = 0.0
                    if geo != 0:
                        vk = P[e] * KGn[e, i, j]
                        if geo == 1:
                            vk += g[i, e] * axial_row[e, j]
                    vc = 0.0
                    if dyn:
                        vc = sp[e] * Gn[e, i, j]
                        if j == 3 or j == 9:
                            vc += 0.5 * vd[i, e]
                    Xk[i, j] = vk
                    Xc[i, j] = vc
            _flush_elem(blocks, kd, cd, es, e, Xk, Xc, fr, D, L, U, cK, cC)
    _tangent_nodes(qf, vf, dyn, ns, kd, cd, cidx, cpar, me, ub, dcoef, bnode, bG, blocks, fr, D, cK, cC)
    return P
