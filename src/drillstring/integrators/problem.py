"""What a model must provide to be integrated in time.

The integrators solve the semi-discrete equation of motion

    M a + g(t, q, v) = 0,

where ``q`` are the generalized displacements, ``v = dq/dt``, ``a = d2q/dt2``, ``M`` is a constant
mass matrix and ``g`` is the net force *opposing* motion: internal (elastic) forces, damping and
contact forces minus the external (applied) forces, all in the model's own SI units (N or N*m per
degree of freedom). The tangents are ``K = dg/dq`` and ``C = dg/dv``.

Matrices may be dense ``numpy`` arrays or ``scipy.sparse`` matrices (banded models should return
sparse CSC/CSR matrices; the integrators factorize them with SuperLU).
"""
from __future__ import annotations

from typing import Callable, Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class SecondOrderProblem(Protocol):
    """Protocol implemented by every time-integrable model.

    Attributes
    ----------
    n_dof:
        Number of unknowns.
    """

    n_dof: int

    def mass(self):
        """Constant mass matrix M (n_dof x n_dof)."""

    def force(self, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Net resisting force g(t, q, v) (internal + damping + contact - external)."""

    def tangent_stiffness(self, t: float, q: np.ndarray, v: np.ndarray):
        """K = dg/dq at (t, q, v)."""

    def tangent_damping(self, t: float, q: np.ndarray, v: np.ndarray):
        """C = dg/dv at (t, q, v); may return None when g does not depend on v."""

    # Optional: a model may also define
    #     iteration_matrix(t, q, v, cM, cC, cK) -> cM*M + cC*C + cK*K
    # to assemble the Newton matrix of implicit schemes itself (e.g. into a fixed sparsity
    # pattern), which avoids generic sparse additions in the hot loop.


class LinearProblem:
    """M a + C v + K q = f(t): a linear model with constant matrices.

    Parameters
    ----------
    M, K:
        Mass and stiffness matrices (dense or sparse).
    C:
        Damping matrix, or None for an undamped model.
    f:
        External force as a function of time, or None for free vibration.
    """

    def __init__(self, M, K, C=None, f: Callable[[float], np.ndarray] | None = None):
        self._M = M
        self._K = K
        self._C = C
        self._f = f
        self.n_dof = M.shape[0]

    def mass(self):
        return self._M

    def force(self, t, q, v):
        g = self._K @ q
        if self._C is not None:
            g = g + self._C @ v
        if self._f is not None:
            g = g - self._f(t)
        return np.asarray(g, dtype=float)

    def tangent_stiffness(self, t, q, v):
        return self._K

    def tangent_damping(self, t, q, v):
        return self._C

    def energy(self, q: np.ndarray, v: np.ndarray) -> float:
        """Kinetic plus strain energy 0.5 v'Mv + 0.5 q'Kq (J)."""
        return 0.5 * float(v @ (self._M @ v)) + 0.5 * float(q @ (self._K @ q))
