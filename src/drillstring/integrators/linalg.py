"""Small linear-algebra helpers shared by the integrators (dense or sparse, same calls)."""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic


def combine(terms) -> "np.ndarray | sp.csc_matrix":
    """Sum c_i * A_i over ``terms`` = [(c, A), ...], skipping A = None or c = 0.

    The result is sparse CSC if any operand is sparse, dense otherwise.
    """
    mats = [(c, A) for c, A in terms if A is not None and c != 0.0]
    if any(sp.issparse(A) for _, A in mats):
        out = None
        for c, A in mats:
            A = sp.csc_matrix(A) if sp.issparse(A) else sp.csc_matrix(np.asarray(A))
            out = c * A if out is None else out + c * A
        return out.tocsc()
    out = None
    for c, A in mats:
        out = c * np.asarray(A, dtype=float) if out is None else out + c * np.asarray(A, dtype=float)
    return out


class BlockTridiagonal:
    """A square block-tridiagonal matrix (chains of 2-node elements, blocks = nodes).

    D (nb,k,k) diagonal blocks, L (nb−1,k,k) the blocks below them (block row i+1, column i),
    U (nb−1,k,k) those above (row i, column i+1). ``index`` (n,) places the matrix's unknowns in
    the flat block vector (nb·k,); the other entries are padding, with a unit diagonal there.
    """

    def __init__(self, D, L, U, index):
        self.D, self.L, self.U = D, L, U
        self.index = np.asarray(index, dtype=np.int64)
        self.shape = (self.index.size, self.index.size)

    def tocsc(self) -> sp.csc_matrix:
        nb, k = self.D.shape[0], self.D.shape[1]
        r = np.arange(k)
        blocks, rows, cols = [], [], []
        for B, r0, c0 in ((self.D, 0, 0), (self.L, 1, 0), (self.U, 0, 1)):
            i = np.arange(B.shape[0])
            rows.append(((i + r0)[:, None, None] * k + r[None, :, None]).repeat(k, 2).ravel())
            cols.append(((i + c0)[:, None, None] * k + r[None, None, :]).repeat(k, 1).ravel())
            blocks.append(B.ravel())
        A = sp.csc_matrix((np.concatenate(blocks), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(nb * k, nb * k))
        return A[self.index][:, self.index].tocsc()


@njit(cache=True)
def _matmul(A, B, out, sign):
    """out = A B (sign 0) or out += sign·A B, small square blocks."""
    k = A.shape[0]
    for i in range(k):
        for j in range(k):
            s = 0.0
            for m in range(k):
                s += A[i, m] * B[m, j]
            out[i, j] = s if sign == 0.0 else out[i, j] + sign * s


@njit(cache=True)
def _inverse(W, out):
    """out = W⁻¹ by Gauss–Jordan with partial pivoting (small blocks, W overwritten); False if
    W is singular."""
    k = W.shape[0]
    for i in range(k):
        for j in range(k):
            out[i, j] = 1.0 if i == j else 0.0
    for c in range(k):
        p = c
        for r in range(c + 1, k):
            if abs(W[r, c]) > abs(W[p, c]):
                p = r
        if W[p, c] == 0.0 or not np.isfinite(W[p, c]):
            return False
        if p != c:
            for j in range(k):
                W[c, j], W[p, j] = W[p, j], W[c, j]
                out[c, j], out[p, j] = out[p, j], out[c, j]
        inv = 1.0 / W[c, c]
        for j in range(k):
            W[c, j] *= inv
            out[c, j] *= inv
        for r in range(k):
            if r != c:
                m = W[r, c]
                if m != 0.0:
                    for j in range(k):
                        W[r, j] -= m * W[c, j]
                        out[r, j] -= m * out[c, j]
    return True


@njit(cache=True)
def _max_abs(A):
    m = 0.0
    for i in range(A.shape[0]):
        for j in range(A.shape[1]):
            m = max(m, abs(A[i, j]))
    return m


@njit(cache=True)
def _bt_factor(D, L, U):
    """Block LU without pivoting between blocks (the pivot blocks are inverted with pivoting).

    Returns G_i = L_i P_i⁻¹, H_i = P_i⁻¹ U_i, P_i⁻¹ and the growth max|P_i| / max|D_i| (large:
    the unpivoted elimination is not safe for this matrix; inf for a singular pivot block).
    """
    nb = D.shape[0]
    G = np.empty_like(L)
    H = np.empty_like(U)
    Pinv = np.empty_like(D)
    Pk = D[0].copy()
    growth = 1.0
    for i in range(nb):
        if i > 0:
            _matmul(L[i - 1], Pinv[i - 1], G[i - 1], 0.0)
            Pk[:, :] = D[i]
            _matmul(G[i - 1], U[i - 1], Pk, -1.0)
            growth = max(growth, _max_abs(Pk) / max(_max_abs(D[i]), 1e-300))
        if not _inverse(Pk, Pinv[i]):
            return G, H, Pinv, np.inf
        if i > 0:
            _matmul(Pinv[i - 1], U[i - 1], H[i - 1], 0.0)
    return G, H, Pinv, growth


# --------------------------------------------------------------------------------------------
# 6×6 blocks (beam nodes): block rows as 6-wide vectors.
#
# numba leaves LLVM's SLP vectorizer off and fully unrolls 6-trip loops before the loop
# vectorizer sees them, so the scalar 6×6 code runs one multiply-add at a time. The intrinsics
# below emit each 6-entry row operation as a <4 x double> and a <2 x double>: every output
# entry gets the very multiplications and additions of the scalar loops, in the same order
# (lanes are independent; no fast-math flags, so no FMA contraction or reassociation), hence
# the same bits. They take C-contiguous float64 arrays of any shape and flat element offsets.
#
# The block LU of _bt_factor6 stores each block of G, H and P⁻¹ TRANSPOSED (X[i][c, r] is
# block i's entry (r, c)): a column of a block is then a contiguous row, and the solve's
# x_r = Σ_c X[r, c]·y_c runs over the 6 rows r at once. _bt_factor / _bt_solve (other block
# sizes) keep the blocks as they are. Factorization.to_arrays marks the layout.
_F64 = ir.DoubleType()
_V4, _V2 = ir.VectorType(_F64, 4), ir.VectorType(_F64, 2)
_I64, _I32 = ir.IntType(64), ir.IntType(32)
_BLOCK6_LAYOUT = "transposed"    # Factorization.to_arrays' mark of the 6×6 layout above


def _c_f64(*tys) -> bool:
    return all(isinstance(t, types.Array) and t.dtype == types.float64 and t.layout == "C" for t in tys)


def _ptr(context, builder, ty, val):
    return context.make_array(ty)(context, builder, val).data


def _at(builder, off, k):
    return builder.add(off, ir.Constant(_I64, k))


def _load6(builder, base, off):
    """The 6 doubles at base + off as (<4 x double>, <2 x double>) (unaligned loads)."""
    p = builder.gep(base, [off])
    a = builder.load(builder.bitcast(p, _V4.as_pointer()), align=8)
    b = builder.load(builder.bitcast(builder.gep(p, [ir.Constant(_I64, 4)]), _V2.as_pointer()), align=8)
    return a, b


def _store6(builder, base, off, v):
    p = builder.gep(base, [off])
    builder.store(v[0], builder.bitcast(p, _V4.as_pointer()), align=8)
    builder.store(v[1], builder.bitcast(builder.gep(p, [ir.Constant(_I64, 4)]), _V2.as_pointer()), align=8)


def _scalar(builder, base, off):
    return builder.load(builder.gep(base, [off]))


def _bcast(builder, x):
    """x in every lane."""
    v = builder.insert_element(ir.Constant(_V4, ir.Undefined), x, ir.Constant(_I32, 0))
    undef = ir.Constant(_V4, ir.Undefined)
    return (builder.shuffle_vector(v, undef, ir.Constant(ir.VectorType(_I32, 4), [0] * 4)),
            builder.shuffle_vector(v, undef, ir.Constant(ir.VectorType(_I32, 2), [0] * 2)))


def _lanes(f, a, b):
    return f(a[0], b[0]), f(a[1], b[1])


def _zero6():
    return ir.Constant(_V4, [0.0] * 4), ir.Constant(_V2, [0.0] * 2)


def _row_sum(builder, pa, ia, sa, pb, ib):
    """Σ_m A[ia + m·sa]·B[ib + 6m : +6], from 0.0 in the order m = 0..5 (the scalar ``s += a·b``)."""
    s = _zero6()
    for m in range(6):
        a = _bcast(builder, _scalar(builder, pa, builder.add(ia, builder.mul(sa, ir.Constant(_I64, m)))))
        s = _lanes(builder.fadd, s, _lanes(builder.fmul, a, _load6(builder, pb, _at(builder, ib, 6 * m))))
    return s


@intrinsic
def _rowmat6(typingctx, A, ia, sa, B, ib, O, io):
    """O[io : io+6] = Σ_m A[ia + m·sa]·B[ib + 6m : +6]: row ia of the product A·B (sa = 1), or
    of Aᵀ·B (sa = 6), as _matmul6's scalar sums."""
    if not _c_f64(A, B, O):
        return None
    sig = types.void(A, types.intp, types.intp, B, types.intp, O, types.intp)

    def codegen(context, builder, signature, args):
        a, ia_, sa_, b, ib_, o, io_ = args
        s = _row_sum(builder, _ptr(context, builder, A, a), ia_, sa_, _ptr(context, builder, B, b), ib_)
        _store6(builder, _ptr(context, builder, O, o), io_, s)
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def _rowmat6_sub(typingctx, A, ia, B, ib, D, id_, O, io):
    """O[io : io+6] = D[id : id+6] + (−1)·Σ_m A[ia + m]·B[ib + 6m : +6] (_matmul6 with sign −1)."""
    if not _c_f64(A, B, D, O):
        return None
    sig = types.void(A, types.intp, B, types.intp, D, types.intp, O, types.intp)

    def codegen(context, builder, signature, args):
        a, ia_, b, ib_, d, id__, o, io_ = args
        s = _row_sum(builder, _ptr(context, builder, A, a), ia_, ir.Constant(_I64, 1),
                     _ptr(context, builder, B, b), ib_)
        s = _lanes(builder.fmul, _bcast(builder, ir.Constant(_F64, -1.0)), s)
        dv = _load6(builder, _ptr(context, builder, D, d), id__)
        _store6(builder, _ptr(context, builder, O, o), io_, _lanes(builder.fadd, dv, s))
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def _row_axpy6(typingctx, W, iw, m, S, is_):
    """W[iw : iw+6] = W[iw : iw+6] − m·S[is : is+6]."""
    if not _c_f64(W, S):
        return None
    sig = types.void(W, types.intp, types.float64, S, types.intp)

    def codegen(context, builder, signature, args):
        w, iw_, m_, s, is__ = args
        pw = _ptr(context, builder, W, w)
        t = _lanes(builder.fmul, _bcast(builder, m_), _load6(builder, _ptr(context, builder, S, s), is__))
        _store6(builder, pw, iw_, _lanes(builder.fsub, _load6(builder, pw, iw_), t))
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def _row_scale6(typingctx, W, iw, s):
    """W[iw : iw+6] = W[iw : iw+6]·s."""
    if not _c_f64(W):
        return None
    sig = types.void(W, types.intp, types.float64)

    def codegen(context, builder, signature, args):
        w, iw_, s_ = args
        pw = _ptr(context, builder, W, w)
        _store6(builder, pw, iw_, _lanes(builder.fmul, _load6(builder, pw, iw_), _bcast(builder, s_)))
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def _swap_rows6(typingctx, W, i, j):
    """The rows W[i : i+6] and W[j : j+6] exchanged (i = j: unchanged)."""
    if not _c_f64(W):
        return None
    sig = types.void(W, types.intp, types.intp)

    def codegen(context, builder, signature, args):
        w, i_, j_ = args
        pw = _ptr(context, builder, W, w)
        a, b = _load6(builder, pw, i_), _load6(builder, pw, j_)
        _store6(builder, pw, i_, b)
        _store6(builder, pw, j_, a)
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def _absmax36(typingctx, A, ia):
    """max(0, max |A[ia : ia+36]| over the non-NaN entries): _max_abs's value. Its scalar
    ``m = max(m, |a|)`` from m = 0 never takes a NaN (NaN is not greater), and the maximum of
    the other values does not depend on the order in which they are compared."""
    if not _c_f64(A):
        return None
    sig = types.float64(A, types.intp)

    def codegen(context, builder, signature, args):
        a, ia_ = args
        pa = _ptr(context, builder, A, a)
        mod = builder.module
        fabs = (cgutils.get_or_insert_function(mod, ir.FunctionType(_V4, [_V4]), "llvm.fabs.v4f64"),
                cgutils.get_or_insert_function(mod, ir.FunctionType(_V2, [_V2]), "llvm.fabs.v2f64"))
        acc = _zero6()
        for r in range(6):
            v = _load6(builder, pa, _at(builder, ia_, 6 * r))
            v = tuple(builder.call(f, [x]) for f, x in zip(fabs, v))
            acc = tuple(builder.select(builder.fcmp_ordered(">", x, m), x, m) for x, m in zip(v, acc))
        lanes = [builder.extract_element(acc[0], ir.Constant(_I32, k)) for k in range(4)] + \
                [builder.extract_element(acc[1], ir.Constant(_I32, k)) for k in range(2)]
        m = lanes[0]
        for x in lanes[1:]:
            m = builder.select(builder.fcmp_ordered(">", x, m), x, m)
        return m

    return sig, codegen


@intrinsic
def _forward6(typingctx, GT, ig, src, isrc, y, o):
    """y[o : o+6] = src[isrc : isrc+6] − Σ_c GT[ig + 6c : +6]·y[o − 6 + c]: one block row of the
    forward sweep (src: y itself, or b where the block's 6 unknowns are b's next 6), G_{i−1}
    stored transposed (the sums of _bt_solve's loop over c, lane by lane)."""
    if not _c_f64(GT, src, y):
        return None
    sig = types.void(GT, types.intp, src, types.intp, y, types.intp)

    def codegen(context, builder, signature, args):
        g, ig_, sr, is_, yy, o_ = args
        pg, ps, py = _ptr(context, builder, GT, g), _ptr(context, builder, src, sr), _ptr(context, builder, y, yy)
        s = _zero6()
        for c in range(6):
            yc = _bcast(builder, _scalar(builder, py, _at(builder, o_, c - 6)))
            s = _lanes(builder.fadd, s, _lanes(builder.fmul, _load6(builder, pg, _at(builder, ig_, 6 * c)), yc))
        _store6(builder, py, o_, _lanes(builder.fsub, _load6(builder, ps, is_), s))
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def _back6(typingctx, PT, ip, HT, ih, y, x, o, last):
    """x[o : o+6] = Σ_c (PT[ip + 6c : +6]·y[o + c] − HT[ih + 6c : +6]·x[o + 6 + c]) (``last``:
    without the H terms): one block row of the back sweep, P⁻¹_i and H_i stored transposed."""
    if not _c_f64(PT, HT, y, x) or not isinstance(last, types.BooleanLiteral):
        return None
    sig = types.void(PT, types.intp, HT, types.intp, y, x, types.intp, last)
    no_h = last.literal_value

    def codegen(context, builder, signature, args):
        p, ip_, h, ih_, yy, xx, o_, _ = args
        pp, ph = _ptr(context, builder, PT, p), _ptr(context, builder, HT, h)
        py, px = _ptr(context, builder, y, yy), _ptr(context, builder, x, xx)
        s = _zero6()
        for c in range(6):
            t = _lanes(builder.fmul, _load6(builder, pp, _at(builder, ip_, 6 * c)),
                       _bcast(builder, _scalar(builder, py, _at(builder, o_, c))))
            if not no_h:
                t = _lanes(builder.fsub, t, _lanes(builder.fmul, _load6(builder, ph, _at(builder, ih_, 6 * c)),
                                                  _bcast(builder, _scalar(builder, px, _at(builder, o_, 6 + c)))))
            s = _lanes(builder.fadd, s, t)
        _store6(builder, px, o_, s)
        return context.get_dummy_value()

    return sig, codegen


@njit(cache=True, inline="always")
def _inverse6_flat(W, out):
    """out (36,) = W⁻¹ (36,, row-major, overwritten): _inverse's pivots and operations in the same
    order, rows as vectors (the pivot search without branches; a swap of row c with itself when
    c is its own pivot changes nothing); False if W is singular."""
    for k in range(36):
        out[k] = 0.0
    for k in range(6):
        out[7 * k] = 1.0
    for c in range(6):
        p = c
        best = abs(W[7 * c])
        for r in range(c + 1, 6):
            a = abs(W[6 * r + c])
            better = a > best
            p = r if better else p
            best = a if better else best
        wp = W[6 * p + c]
        if wp == 0.0 or not np.isfinite(wp):
            return False
        _swap_rows6(W, 6 * c, 6 * p)
        _swap_rows6(out, 6 * c, 6 * p)
        inv = 1.0 / W[7 * c]
        _row_scale6(W, 6 * c, inv)
        _row_scale6(out, 6 * c, inv)
        for r in range(6):
            if r != c:
                m = W[6 * r + c]
                if m != 0.0:
                    _row_axpy6(W, 6 * r, m, W, 6 * c)
                    _row_axpy6(out, 6 * r, m, out, 6 * c)
    return True


@njit(cache=True, inline="always")
def _transpose6_into(S, X, off):
    """X[off + 6c + r] = S[6r + c]: a row-major 6×6 block stored transposed (S, X flat)."""
    for r in range(6):
        for c in range(6):
            X[off + 6 * c + r] = S[6 * r + c]


@njit(cache=True)
def _bt_factor6(D, L, U):
    """:func:`_bt_factor` for 6×6 blocks (beam nodes): the same arithmetic in the same order (the
    same bits), block rows as vectors; G, H and P⁻¹ come with every block TRANSPOSED (the layout
    :func:`_bt_solve6` takes; ``_BLOCK6_LAYOUT``)."""
    D, L, U = np.ascontiguousarray(D), np.ascontiguousarray(L), np.ascontiguousarray(U)
    nb = D.shape[0]
    if D.shape[1] != 6 or D.shape[2] != 6 or L.shape != (max(nb - 1, 0), 6, 6) or U.shape != L.shape:
        raise ValueError("_bt_factor6: D must be (nb, 6, 6), L and U (nb - 1, 6, 6)")
    G = np.empty_like(L)
    H = np.empty_like(U)
    Pinv = np.empty_like(D)
    growth = 1.0
    if nb == 0:
        return G, H, Pinv, growth
    Pk = D[0].copy().reshape(36)     # the pivot block, inverted in place
    Pprev = np.empty(36)             # P⁻¹_{i−1} row-major (G_{i−1} = L_{i−1} P⁻¹_{i−1} takes its rows)
    Pcur = np.empty(36)
    Gs = np.empty(36)                # G_{i−1} row-major (the Schur complement takes its entries)
    Gflat, Pflat = G.reshape(-1), Pinv.reshape(-1)
    for i in range(nb):
        o = (i - 1) * 36
        if i > 0:
            for r in range(6):
                _rowmat6(L, o + 6 * r, 1, Pprev, 0, Gs, 6 * r)
            for r in range(6):
                _rowmat6_sub(Gs, 6 * r, U, o, D, i * 36 + 6 * r, Pk, 6 * r)
            growth = max(growth, _absmax36(Pk, 0) / max(_absmax36(D, i * 36), 1e-300))
        if not _inverse6_flat(Pk, Pcur):
            return G, H, Pinv, np.inf
        _transpose6_into(Pcur, Pflat, i * 36)
        if i > 0:
            _transpose6_into(Gs, Gflat, o)
            # Hᵀ[c, :] = Σ_m U[m, c]·(P⁻¹)ᵀ[m, :]: H[r, c] = Σ_m P⁻¹[r, m]·U[m, c], the same
            # products (a·b = b·a) summed in the same order, written transposed directly
            for c in range(6):
                _rowmat6(U, o + c, 6, Pinv, o, H, o + 6 * c)
        Pprev, Pcur = Pcur, Pprev
    return G, H, Pinv, growth


@njit(cache=True)
def _bt_solve6(G, H, Pinv, index, b):
    """:func:`_bt_solve` for the 6×6 block LU of :func:`_bt_factor6` (blocks transposed): the
    same sums in the same order, a block row at a time as vectors. With ``index`` strictly
    ascending, b's entries are placed during the forward sweep and the solution's read out
    during the back sweep, a whole block of 6 at once where its unknowns are 6 consecutive
    entries of b (most blocks: only prescribed DOFs leave gaps); otherwise beforehand and
    afterwards (the same result)."""
    nb = Pinv.shape[0]
    n = index.shape[0]
    # the row operations read raw memory: the shapes they assume, checked once
    if (Pinv.shape[1] != 6 or Pinv.shape[2] != 6 or G.shape != (max(nb - 1, 0), 6, 6) or H.shape != G.shape
            or b.shape[0] != n):
        raise ValueError("_bt_solve6: G, H (nb - 1, 6, 6), P⁻¹ (nb, 6, 6) and b (index.size,) expected")
    y = np.zeros(nb * 6)
    x = np.empty(nb * 6)
    out = np.empty(n)
    if nb == 0:
        return out
    strict = n == 0 or (index[0] >= 0 and index[n - 1] < nb * 6)
    for k in range(1, n):
        strict &= index[k] > index[k - 1]
    if not strict:
        for m in range(n):
            if index[m] < 0 or index[m] >= nb * 6:
                raise IndexError("_bt_solve6: index out of range")
            y[index[m]] = b[m]
        for i in range(1, nb):
            _forward6(G, (i - 1) * 36, y, i * 6, y, i * 6)
        _back6(Pinv, (nb - 1) * 36, Pinv, 0, y, x, (nb - 1) * 6, True)
        for i in range(nb - 2, -1, -1):
            _back6(Pinv, i * 36, H, i * 36, y, x, i * 6, False)
        for m in range(n):
            out[m] = x[index[m]]
        return out
    m = 0
    for i in range(nb):
        o = i * 6
        # strictly ascending: the entries m..m+5 are the block's 6 unknowns if the ends are
        if m + 5 < n and index[m] == o and index[m + 5] == o + 5:
            if i > 0:
                _forward6(G, (i - 1) * 36, b, m, y, o)
            else:
                for r in range(6):
                    y[r] = b[m + r]
            m += 6
        else:
            while m < n and index[m] < o + 6:
                y[index[m]] = b[m]
                m += 1
            if i > 0:
                _forward6(G, (i - 1) * 36, y, o, y, o)
    m = n - 1
    for i in range(nb - 1, -1, -1):
        o = i * 6
        if i == nb - 1:
            _back6(Pinv, i * 36, Pinv, 0, y, x, o, True)
        else:
            _back6(Pinv, i * 36, H, i * 36, y, x, o, False)
        if m >= 5 and index[m] == o + 5 and index[m - 5] == o:
            for r in range(6):
                out[m - 5 + r] = x[o + r]
            m -= 6
        else:
            while m >= 0 and index[m] >= o:
                out[m] = x[index[m]]
                m -= 1
    return out


@njit(cache=True)
def _bt_solve(G, H, Pinv, index, b):
    """x = A⁻¹ b: forward y_i = b_i − G_{i−1} y_{i−1}, back x_i = P_i⁻¹ y_i − H_i x_{i+1}."""
    nb, k = Pinv.shape[0], Pinv.shape[1]
    y = np.zeros(nb * k)
    for m in range(index.shape[0]):
        y[index[m]] = b[m]
    for i in range(1, nb):
        o = i * k
        for r in range(k):
            s = 0.0
            for c in range(k):
                s += G[i - 1, r, c] * y[o - k + c]
            y[o + r] -= s
    x = np.empty(nb * k)
    for i in range(nb - 1, -1, -1):
        o = i * k
        for r in range(k):
            s = 0.0
            for c in range(k):
                s += Pinv[i, r, c] * y[o + c]
            if i < nb - 1:
                for c in range(k):
                    s -= H[i, r, c] * x[o + k + c]
            x[o + r] = s
    out = np.empty(index.shape[0])
    for m in range(index.shape[0]):
        out[m] = x[index[m]]
    return out


_MAX_GROWTH = 1e8   # block pivots that grow beyond this go to SuperLU instead


class Factorization:
    """LU factorization of a square matrix: dense (LAPACK), block-tridiagonal or sparse (SuperLU).

    ``tag`` lets the caller remember what the matrix was built for (e.g. the step size), so a
    factorization is only reused where it applies.
    """

    def __init__(self, A, tag=None):
        self.tag = tag
        if isinstance(A, BlockTridiagonal):
            if not (np.all(np.isfinite(A.D)) and np.all(np.isfinite(A.L)) and np.all(np.isfinite(A.U))):
                raise ValueError("array must not contain infs or NaNs")
            factor = _bt_factor6 if A.D.shape[1] == 6 else _bt_factor
            G, H, Pinv, growth = factor(A.D, A.L, A.U)
            if growth <= _MAX_GROWTH:
                self._lu = (G, H, Pinv, A.index)
                self._kind = "block"
                return
            A = A.tocsc()
        if sp.issparse(A):
            # the matrix is kept: SuperLU's factors cannot be read back, a checkpoint
            # (:meth:`to_arrays`) refactorizes it, with the same result
            self._A = sp.csc_matrix(A)
            self._lu = spla.splu(self._A)
            self._kind = "sparse"
        else:
            self._lu = sla.lu_factor(np.asarray(A, dtype=float), check_finite=True)
            self._kind = "dense"

    @classmethod
    def block(cls, G, H, Pinv, index, tag=None) -> "Factorization":
        """The block LU (G, H, P⁻¹ of :func:`_bt_factor6` / :func:`_bt_factor`, ``index``) computed
        elsewhere (a compiled caller that refactorized itself), as ``Factorization(A)`` keeps it
        (6×6 blocks: transposed, as :func:`_bt_factor6` gives them)."""
        self = cls.__new__(cls)
        self.tag, self._kind, self._lu = tag, "block", (G, H, Pinv, np.asarray(index, np.int64))
        return self

    def to_arrays(self) -> dict:
        """The factorization as plain arrays and scalars (a checkpoint; :meth:`from_arrays`
        rebuilds one whose solves are the same to the last bit). ``tag`` must be a number or None."""
        d = {"kind": self._kind, "tag": np.nan if self.tag is None else float(self.tag)}
        if self._kind == "block":
            d.update(zip(("G", "H", "Pinv", "index"), self._lu))
            d["layout"] = _BLOCK6_LAYOUT if self._lu[2].shape[1] == 6 else "rows"
        elif self._kind == "dense":
            d.update(zip(("lu", "piv"), self._lu))
        else:
            A = self._A
            d.update(data=A.data, indices=A.indices, indptr=A.indptr, shape=np.array(A.shape))
        return d

    @classmethod
    def from_arrays(cls, d: dict) -> "Factorization":
        """The factorization saved by :meth:`to_arrays` (a sparse one is refactorized from its matrix)."""
        tag = float(d["tag"])
        tag = None if np.isnan(tag) else tag
        kind = str(d["kind"])
        if kind == "sparse":
            A = sp.csc_matrix((np.asarray(d["data"], float), np.asarray(d["indices"]), np.asarray(d["indptr"])),
                              shape=tuple(int(n) for n in d["shape"]))
            return cls(A, tag=tag)
        self = cls.__new__(cls)
        self.tag, self._kind = tag, kind
        if kind == "block":
            G, H, Pinv = (np.asarray(d[k], float) for k in ("G", "H", "Pinv"))
            if Pinv.shape[1] == 6 and d.get("layout") != _BLOCK6_LAYOUT:   # saved before 6×6 blocks were kept transposed
                G, H, Pinv = (X.transpose(0, 2, 1) for X in (G, H, Pinv))
            self._lu = (np.ascontiguousarray(G), np.ascontiguousarray(H), np.ascontiguousarray(Pinv),
                        np.ascontiguousarray(d["index"], np.int64))
        elif kind == "dense":
            self._lu = (np.asarray(d["lu"], float), np.asarray(d["piv"]))
        else:
            raise ValueError(f"unknown factorization kind {kind!r}")
        return self

    def solve(self, b: np.ndarray) -> np.ndarray:
        if self._kind == "block":
            G, H, Pinv, index = self._lu
            solve = _bt_solve6 if Pinv.shape[1] == 6 else _bt_solve
            return solve(G, H, Pinv, index, np.asarray(b, dtype=float))
        if self._kind == "dense":
            return sla.lu_solve(self._lu, b, check_finite=False)
        return self._lu.solve(b)


def diagonal_if_diagonal(A) -> np.ndarray | None:
    """The diagonal of A if A is diagonal (cheap explicit solves), else None."""
    if sp.issparse(A):
        A = sp.csr_matrix(A)
        d = A.diagonal()
        if A.nnz == np.count_nonzero(d) or abs(A - sp.diags(d)).sum() == 0.0:
            return np.asarray(d, dtype=float)
        return None
    A = np.asarray(A, dtype=float)
    d = np.diag(A).copy()
    if np.count_nonzero(A - np.diag(d)) == 0:
        return d
    return None
