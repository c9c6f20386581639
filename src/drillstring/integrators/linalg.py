"""Small linear-algebra helpers shared by the integrators (dense or sparse, same calls)."""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit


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


@njit(cache=True)
def _matmul6(A, B, out, sign):
    """:func:`_matmul` for 6×6 blocks (constant bounds: unrolled; the same sums in the same order)."""
    for i in range(6):
        for j in range(6):
            s = 0.0
            for m in range(6):
                s += A[i, m] * B[m, j]
            out[i, j] = s if sign == 0.0 else out[i, j] + sign * s


@njit(cache=True)
def _inverse6(W, out):
    """:func:`_inverse` for 6×6 blocks (the same pivots and operations in the same order)."""
    for i in range(6):
        for j in range(6):
            out[i, j] = 1.0 if i == j else 0.0
    for c in range(6):
        p = c
        for r in range(c + 1, 6):
            if abs(W[r, c]) > abs(W[p, c]):
                p = r
        if W[p, c] == 0.0 or not np.isfinite(W[p, c]):
            return False
        if p != c:
            for j in range(6):
                W[c, j], W[p, j] = W[p, j], W[c, j]
                out[c, j], out[p, j] = out[p, j], out[c, j]
        inv = 1.0 / W[c, c]
        for j in range(6):
            W[c, j] *= inv
            out[c, j] *= inv
        for r in range(6):
            if r != c:
                m = W[r, c]
                if m != 0.0:
                    for j in range(6):
                        W[r, j] -= m * W[c, j]
                        out[r, j] -= m * out[c, j]
    return True


@njit(cache=True)
def _bt_factor6(D, L, U):
    """:func:`_bt_factor` for 6×6 blocks (beam nodes): the same arithmetic in the same order,
    with constant loop bounds the compiler unrolls (as :func:`_bt_solve6`)."""
    nb = D.shape[0]
    G = np.empty_like(L)
    H = np.empty_like(U)
    Pinv = np.empty_like(D)
    Pk = D[0].copy()
    growth = 1.0
    for i in range(nb):
        if i > 0:
            _matmul6(L[i - 1], Pinv[i - 1], G[i - 1], 0.0)
            Pk[:, :] = D[i]
            _matmul6(G[i - 1], U[i - 1], Pk, -1.0)
            growth = max(growth, _max_abs(Pk) / max(_max_abs(D[i]), 1e-300))
        if not _inverse6(Pk, Pinv[i]):
            return G, H, Pinv, np.inf
        if i > 0:
            _matmul6(Pinv[i - 1], U[i - 1], H[i - 1], 0.0)
    return G, H, Pinv, growth


@njit(cache=True)
def _bt_solve6(G, H, Pinv, index, b):
    """:func:`_bt_solve` for 6×6 blocks (beam nodes): constant loop bounds that the compiler
    unrolls, about twice as fast as the general version."""
    nb = Pinv.shape[0]
    y = np.zeros(nb * 6)
    for m in range(index.shape[0]):
        y[index[m]] = b[m]
    for i in range(1, nb):
        o = i * 6
        g = G[i - 1]
        for r in range(6):
            s = 0.0
            for c in range(6):
                s += g[r, c] * y[o - 6 + c]
            y[o + r] -= s
    x = np.empty(nb * 6)
    for i in range(nb - 1, -1, -1):
        o = i * 6
        p = Pinv[i]
        if i < nb - 1:
            h = H[i]
            for r in range(6):
                s = 0.0
                for c in range(6):
                    s += p[r, c] * y[o + c] - h[r, c] * x[o + 6 + c]
                x[o + r] = s
        else:
            for r in range(6):
                s = 0.0
                for c in range(6):
                    s += p[r, c] * y[o + c]
                x[o + r] = s
    out = np.empty(index.shape[0])
    for m in range(index.shape[0]):
        out[m] = x[index[m]]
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
        elsewhere (a compiled caller that refactorized itself), as ``Factorization(A)`` keeps it."""
        self = cls.__new__(cls)
        self.tag, self._kind, self._lu = tag, "block", (G, H, Pinv, np.asarray(index, np.int64))
        return self

    def to_arrays(self) -> dict:
        """The factorization as plain arrays and scalars (a checkpoint; :meth:`from_arrays`
        rebuilds one whose solves are the same to the last bit). ``tag`` must be a number or None."""
        d = {"kind": self._kind, "tag": np.nan if self.tag is None else float(self.tag)}
        if self._kind == "block":
            d.update(zip(("G", "H", "Pinv", "index"), self._lu))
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
            self._lu = (np.ascontiguousarray(d["G"], float), np.ascontiguousarray(d["H"], float),
                        np.ascontiguousarray(d["Pinv"], float), np.ascontiguousarray(d["index"], np.int64))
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
