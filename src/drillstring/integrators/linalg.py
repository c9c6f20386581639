"""Small linear-algebra helpers shared by the integrators (dense or sparse, same calls)."""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit
from scipy.linalg import lapack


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


class BandedMatrix:
    """A square band matrix in LAPACK ``gbtrf`` storage: ``ab`` (2 kl + ku + 1, n), A[i, j] at
    ab[kl + ku + i − j, j], the first kl rows workspace for the pivoting."""

    def __init__(self, ab, kl: int, ku: int):
        self.ab, self.kl, self.ku = ab, int(kl), int(ku)
        self.shape = (ab.shape[1], ab.shape[1])


@njit(cache=True)
def _gb_solve(lu, piv, kl, ku, b):
    """x = A⁻¹ b from the ``gbtrf`` factors (the column-oriented loops of LAPACK ``gbtrs``)."""
    n = b.shape[0]
    x = b.copy()
    kd = kl + ku
    for j in range(n - 1):
        p = piv[j]
        if p != j:
            tmp = x[p]
            x[p] = x[j]
            x[j] = tmp
        xj = x[j]
        for i in range(1, min(kl, n - 1 - j) + 1):
            x[j + i] -= lu[kd + i, j] * xj
    for j in range(n - 1, -1, -1):
        x[j] /= lu[kd, j]
        xj = x[j]
        for i in range(max(0, j - kd), j):
            x[i] -= lu[kd + i - j, j] * xj
    return x


class Factorization:
    """LU factorization of a square matrix: dense or banded (LAPACK) or sparse (SuperLU).

    ``tag`` lets the caller remember what the matrix was built for (e.g. the step size), so a
    factorization is only reused where it applies.
    """

    def __init__(self, A, tag=None):
        self.tag = tag
        if isinstance(A, BandedMatrix):
            if not np.all(np.isfinite(A.ab)):
                raise ValueError("array must not contain infs or NaNs")
            lu, piv, info = lapack.dgbtrf(A.ab, A.kl, A.ku, overwrite_ab=True)
            if info > 0:
                raise np.linalg.LinAlgError(f"singular matrix: U[{info - 1}, {info - 1}] is zero")
            self._lu = (np.asfortranarray(lu), piv.astype(np.int64), A.kl, A.ku)
            self._kind = "banded"
        elif sp.issparse(A):
            self._lu = spla.splu(sp.csc_matrix(A))
            self._kind = "sparse"
        else:
            self._lu = sla.lu_factor(np.asarray(A, dtype=float), check_finite=True)
            self._kind = "dense"

    def solve(self, b: np.ndarray) -> np.ndarray:
        if self._kind == "banded":
            lu, piv, kl, ku = self._lu
            return _gb_solve(lu, piv, kl, ku, np.asarray(b, dtype=float))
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
