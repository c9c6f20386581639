"""The tangent kernel (fem/tangent.py) bit for bit against its plain formulation.

The reference below is the element part as the tangent computed it before its rows became
vectors: each element's 12×12 parts K and C entry by entry (vk = P K_G + g ⊗ ∂P/∂q, vc = Ω G +
½ (G v) on the spin columns), then cK vk + cC vc added to the node blocks in element order,
fixed DOFs left out (or K and C to the CSR data through the slots); the node terms are the
module's own ``_tangent_nodes``, called the same way. Every block entry must have the same bits
(compared as integers: −0.0 ≠ +0.0), on random states, with all three axial-force models, with
and without the dynamic part, with fixed DOFs beyond the supports', and through CSR.
"""
from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from drillstring.fem.kernels import _chord_state, _gather, _rotate, _rows
from drillstring.fem.tangent import _tangent_nodes, tangent_kernel

from test_fast_kernels import build, state


@njit
def _reference(qf, vf, dyn, scale, geo, Pfix, Tb, dmis, EAL, rp, col, ev, grp, gcol, gv, KGn, Gn, axial_row,
               es, ns, kd, cd, cidx, cpar, me, ub, dcoef, bnode, bG, blocks, fr, D, L, U, cK, cC):
    ne = Tb.shape[1]
    xe, d, gc, g = np.empty((12, ne)), np.empty((12, ne)), np.empty((12, ne)), np.empty((12, ne))
    P = np.empty(ne)
    _chord_state(qf, Tb, EAL, Pfix, geo, xe, d, P)
    if geo != 0:
        for i in range(12):
            for e in range(ne):
                d[i, e] += scale * dmis[i, e]
        _rows(rp, col, ev[1], d, gc, False)
        _rotate(Tb, gc, g, True)
    vd, sp = d, P
    if dyn:
        vd, sp = np.empty((12, ne)), np.empty(ne)
        _gather(vf, xe)
        for e in range(ne):
            sp[e] = 0.5 * (xe[3, e] + xe[9, e])
        _rotate(Tb, xe, gc, False)
        _rows(grp, gcol, gv, gc, vd, False)
        _rotate(Tb, vd, gc, True)
        vd[:, :] = gc
    Xk, Xc = np.empty((12, 12)), np.empty((12, 12))
    if geo != 0 or dyn:
        for e in range(ne):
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
                    Xk[i, j], Xc[i, j] = vk, vc
            o = 6 * e
            for i in range(12):
                for j in range(12):
                    if not blocks:
                        kd[es[e * 144 + i * 12 + j]] += Xk[i, j]
                        cd[es[e * 144 + i * 12 + j]] += Xc[i, j]
                        continue
                    if fr[o + i] == 0 or fr[o + j] == 0:
                        continue
                    val = cK * Xk[i, j] + cC * Xc[i, j]
                    if i < 6 and j < 6:
                        D[e, i, j] += val
                    elif i < 6:
                        U[e, i, j - 6] += val
                    elif j < 6:
                        L[e, i - 6, j] += val
                    else:
                        D[e + 1, i - 6, j - 6] += val
    _tangent_nodes(qf, vf, dyn, ns, kd, cd, cidx, cpar, me, ub, dcoef, bnode, bG, blocks, fr, D, cK, cC)
    return P


def _bits(*arrays):
    return [np.ascontiguousarray(a).view(np.int64) for a in arrays]


def _full_state(m, seed):
    q, v = state(m, seed)
    qf, vf, _ = m.expand(q, 0.3, v)
    return qf, vf


CK, CC, CM = 0.55, 1.1e3, 1.7e6     # iteration-matrix weights of the size the integrator uses


@pytest.mark.parametrize("geometric", ["state", "fixed", "none"])
@pytest.mark.parametrize("dyn", [True, False])
def test_blocks_bit_for_bit(geometric, dyn):
    m = build(geometric=geometric, bends=False)
    rng = np.random.default_rng(11)
    for seed in range(4):
        qf, vf = _full_state(m, seed)
        fr = m._fr.copy()
        if seed >= 2:       # more fixed DOFs than the supports': elements on the masked path
            fr[rng.choice(fr.size, 9, replace=False)] = 0
        none = np.zeros(0)
        out = []
        for kernel in (tangent_kernel, _reference):
            D, L, U = (B.copy() for B in m._constant_blocks(CM, CC, CK))
            P = kernel(*m._tangent_args(qf, vf, dyn, 1.0), none, none, *m._tangent_node_args(dyn),
                       True, fr, D, L, U, CK, CC)
            out.append((D, L, U, P))
        for a, b in zip(_bits(*out[0]), _bits(*out[1])):
            assert np.array_equal(a, b)
        if dyn or geometric != "none":   # the element part did add something (else vacuous);
            # in this plane well a quarter of the diagonal blocks' entries take a state term
            D0 = m._constant_blocks(CM, CC, CK)[0]
            assert np.count_nonzero(out[0][0] != D0) > 0.2 * D0.size


@pytest.mark.parametrize("geometric", ["state", "none"])
def test_csr_data_bit_for_bit(geometric):
    m = build(geometric=geometric, bends=False)
    qf, vf = _full_state(m, 5)
    nnz = m.asm.nnz
    out = []
    for kernel in (tangent_kernel, _reference):
        kd, cd = np.zeros(nnz + 1), np.zeros(nnz + 1)
        kd[:nnz], cd[:nnz] = m._K0_data, m._C0_data
        none = np.zeros((0, 6, 6))
        kernel(*m._tangent_args(qf, vf, True, 0.7), kd, cd, *m._tangent_node_args(True),
               False, m._fr, none, none, none, 0.0, 0.0)
        out.append((kd, cd))
    for a, b in zip(_bits(*out[0]), _bits(*out[1])):
        assert np.array_equal(a, b)


def test_iteration_matrix_blocks_bit_for_bit():
    # the model's own call (point mass, drag, unbalance, springs, supports) against the reference
    m = build(bends=False)
    q, v = state(m, 9)
    S = m.iteration_matrix(0.3, q, v, CM, CC, CK)
    qf, vf, _ = m.expand(q, 0.3, v)
    D, L, U = (B.copy() for B in m._constant_blocks(CM, CC, CK))
    none = np.zeros(0)
    _reference(*m._tangent_args(qf, vf, True, 1.0), none, none, *m._tangent_node_args(True),
               True, m._fr, D, L, U, CK, CC)
    for a, b in zip(_bits(S.D, S.L, S.U), _bits(D, L, U)):
        assert np.array_equal(a, b)
