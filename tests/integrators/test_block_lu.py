"""The block-tridiagonal LU of the transient's iteration matrix (integrators.linalg): it solves
A x = b (against SuperLU), its 6×6 vector path is the general scalar one to the last bit, and a
checkpoint's factorization reads back in either block layout."""
from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from drillstring.integrators.linalg import (BlockTridiagonal, Factorization, _bt_factor, _bt_factor6, _bt_solve,
                                            _bt_solve6)


def _matrix(nb, k=6, seed=0, gaps=0):
    """A random block-tridiagonal matrix, diagonally dominant (safe unpivoted block elimination),
    with exact zeros in the blocks (the elimination's zero multipliers) and entries over six
    decades; ``gaps`` unknowns left out of ``index`` (the padding of prescribed DOFs)."""
    rng = np.random.default_rng(seed)
    mag = lambda *s: rng.standard_normal(s) * (rng.random(s) > 0.3) * 10.0 ** rng.uniform(-3, 3, s[:1])[:, None, None]  # noqa: E731
    L, U = mag(nb - 1, k, k), mag(nb - 1, k, k)
    D = mag(nb, k, k)
    # row sums of |D| + |L| + |U| below the diagonal's: strictly dominant
    off = np.abs(D).sum(2) + np.pad(np.abs(L).sum(2), ((1, 0), (0, 0))) + np.pad(np.abs(U).sum(2), ((0, 1), (0, 0)))
    D[:, np.arange(k), np.arange(k)] = 2.0 * off + 1.0
    keep = np.sort(rng.choice(nb * k, size=nb * k - gaps, replace=False))
    for g in np.setdiff1d(np.arange(nb * k), keep):     # padding: a unit row and column, as the FE model's
        i, r = divmod(int(g), k)
        D[i, r, :] = D[i, :, r] = 0.0
        D[i, r, r] = 1.0
        if i > 0:
            L[i - 1, r, :] = U[i - 1, :, r] = 0.0
        if i < nb - 1:
            U[i, r, :] = L[i, :, r] = 0.0
    return BlockTridiagonal(D, L, U, keep)


@pytest.mark.parametrize("nb, gaps", [(1, 0), (2, 1), (7, 0), (60, 3), (420, 2)])
def test_block_solve_solves_the_system_to_round_off(nb, gaps):
    A = _matrix(nb, seed=nb, gaps=gaps)
    S = A.tocsc()
    # the padding's unit diagonal: the matrix on the kept unknowns is S itself
    rng = np.random.default_rng(1)
    f = Factorization(A)
    assert f._kind == "block"
    for _ in range(3):
        b = rng.standard_normal(S.shape[0]) * 10.0 ** rng.uniform(-2, 2)
        x = f.solve(b)
        ref = spla.spsolve(S, b)
        # both are backward-stable solves of a well-conditioned (dominant) matrix: they agree to a
        # few hundred ulps of the solution's scale, and the residual is round-off of |S||x|
        scale = np.abs(ref).max()
        assert np.abs(x - ref).max() <= 1e-12 * scale
        assert np.abs(S @ x - b).max() <= 1e-13 * (abs(S) @ np.abs(x)).max()


@pytest.mark.parametrize("nb", [1, 2, 5, 40])
def test_six_by_six_vector_path_is_the_general_scalar_path_to_the_bit(nb):
    A = _matrix(nb, seed=10 + nb, gaps=nb % 3)
    a, b = _bt_factor(A.D, A.L, A.U), _bt_factor6(A.D, A.L, A.U)
    bits = lambda x, y: np.array_equal(np.asarray(x).view(np.int64), np.asarray(y).view(np.int64))  # noqa: E731
    for x, y in zip(a[:3], b[:3]):
        assert bits(x, y.transpose(0, 2, 1))     # the 6×6 blocks come transposed: the same numbers
    assert a[3] == b[3]
    rhs = np.random.default_rng(2).standard_normal(A.index.size)
    assert bits(_bt_solve6(*b[:3], A.index, rhs), _solve6_reference(*a[:3], A.index, rhs))
    # an index out of order (no longer read during the sweeps): the same solution
    perm = np.random.default_rng(3).permutation(A.index.size)
    assert bits(_bt_solve6(*b[:3], A.index[perm], rhs), _solve6_reference(*a[:3], A.index[perm], rhs))
    np.testing.assert_allclose(_bt_solve(*a[:3], A.index, rhs), _bt_solve6(*b[:3], A.index, rhs), rtol=1e-12,
                               atol=1e-14 * np.abs(rhs).max())   # the general solve: its sums in another order


def _solve6_reference(G, H, Pinv, index, b):
    """The 6×6 block solve's definition in plain Python floats (IEEE doubles, one rounding per
    operation, no fused multiply-add): forward y_i −= Σ_c G_{i−1}[r, c] y_{i−1}[c], back
    x_i[r] = Σ_c (P⁻¹_i[r, c] y_i[c] − H_i[r, c] x_{i+1}[c]), each sum from 0.0 in the order c = 0..5."""
    nb = Pinv.shape[0]
    y = [0.0] * (6 * nb)
    for m, k in enumerate(index):
        y[k] = float(b[m])
    for i in range(1, nb):
        for r in range(6):
            s = 0.0
            for c in range(6):
                s += float(G[i - 1, r, c]) * y[6 * i - 6 + c]
            y[6 * i + r] -= s
    x = [0.0] * (6 * nb)
    for i in range(nb - 1, -1, -1):
        for r in range(6):
            s = 0.0
            for c in range(6):
                t = float(Pinv[i, r, c]) * y[6 * i + c]
                s += t - float(H[i, r, c]) * x[6 * i + 6 + c] if i < nb - 1 else t
            x[6 * i + r] = s
    return np.array([x[k] for k in index])


def test_a_singular_pivot_block_is_reported_as_infinite_growth():
    A = _matrix(4, seed=5)
    rng = np.random.default_rng(6)
    A.D[0] = 0.0          # the first pivot block; the matrix stays regular through L_0, U_0
    A.L[0], A.U[0] = rng.standard_normal((2, 6, 6)) + 4.0 * np.eye(6)
    assert _bt_factor6(A.D, A.L, A.U)[3] == np.inf == _bt_factor(A.D, A.L, A.U)[3]
    b = np.ones(A.index.size)
    f = Factorization(A)                   # handed to SuperLU
    assert f._kind == "sparse"
    assert np.abs(A.tocsc() @ f.solve(b) - b).max() < 1e-10


def test_checkpoint_of_either_block_layout_solves_identically():
    A = _matrix(9, seed=8, gaps=2)
    f = Factorization(A, tag=1.5e-3)
    d = f.to_arrays()
    assert d["layout"] == "transposed"
    b = np.linspace(-1.0, 2.0, A.index.size)
    np.testing.assert_array_equal(Factorization.from_arrays(d).solve(b), f.solve(b))
    # a checkpoint written before the 6×6 blocks were kept transposed: no mark, blocks as they are
    old = {k: (v.transpose(0, 2, 1) if k in ("G", "H", "Pinv") else v) for k, v in d.items() if k != "layout"}
    np.testing.assert_array_equal(Factorization.from_arrays(old).solve(b), f.solve(b))


def test_block_solve_refuses_factors_of_another_size():
    # the vector rows read raw memory: mismatched shapes are refused, not read past their end
    A = _matrix(3, seed=9)
    G, H, Pinv, _ = _bt_factor6(A.D, A.L, A.U)
    b = np.ones(A.index.size)
    with pytest.raises(ValueError, match="_bt_solve6"):
        _bt_solve6(G[:1], H[:1], Pinv, A.index, b)
    with pytest.raises(ValueError, match="_bt_solve6"):
        _bt_solve6(G, H, Pinv, A.index, b[:-1])
    with pytest.raises(ValueError, match="_bt_factor6"):
        _bt_factor6(A.D, A.L[:1], A.U)
