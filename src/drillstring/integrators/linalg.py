"""Small linear-algebra helpers shared by the integrators (dense or sparse, same calls)."""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla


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


class Factorization:
    """LU factorization of a square matrix, dense (LAPACK) or sparse (SuperLU).

    ``tag`` lets the caller remember what the matrix was built for (e.g. the step size), so a
    factorization is only reused where it applies.
    """

    def __init__(self, A, tag=None):
        self.tag = tag
        if sp.issparse(A):
            self._lu = spla.splu(sp.csc_matrix(A))
            self._dense = False
        else:
            self._lu = sla.lu_factor(np.asarray(A, dtype=float), check_finite=True)
            self._dense = True

    def solve(self, b: np.ndarray) -> np.ndarray:
        if self._dense:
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
