"""Adapter from the FE model to the integrators' :class:`SecondOrderProblem` protocol.

FEModel gives ``residual(t, q, v)`` (M a + r = 0) and ``tangent(t, q, v) -> (K, C)``; the
integrators want ``force`` = r, ``tangent_stiffness`` and ``tangent_damping`` separately, and
ask for both at the same (t, q, v) one after the other: the pair is computed once and cached.
The implicit integrators use the fused hooks instead: ``balance`` (one compiled call per Newton
iterate, :mod:`.fused`; None where the model has terms it does not cover), ``force_inertia``
(g and M a in one pass over the elements) and ``iteration_matrix`` (the Newton matrix in block
storage). Call counts and time spent are kept for the benchmark.
"""
from __future__ import annotations

import time

import numpy as np

from .fused import fused_balance


class FEProblem:
    """``SecondOrderProblem`` view of an :class:`~drillstring.fem.model.FEModel`."""

    def __init__(self, model, fused=True):
        self.model = model
        self._balance = fused_balance(model) if fused else None
        if self._balance is None:
            self.balance = None      # the integrator's general path
        self.n_dof = model.n
        self._key = None
        self._KC = None
        self.n_force = 0
        self.n_tangent = 0
        self.t_force = 0.0
        self.t_tangent = 0.0

    def mass(self):
        return self.model.mass()

    def force(self, t, q, v):
        t0 = time.perf_counter()
        r = self.model.residual(t, q, v)
        self.t_force += time.perf_counter() - t0
        self.n_force += 1
        return r

    def balance(self, t, x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf):
        """The Newton iterate's whole evaluation in one compiled call (:mod:`.fused`)."""
        t0 = time.perf_counter()
        out = self._balance(t, x, c0, q_n, v_tilde, bh2, gh, Ma_n, f_n, cm, cf)
        self.t_force += time.perf_counter() - t0
        self.n_force += 1
        return out

    def full_state(self, t, q, v, a):
        """Full q, v, a of a state: the fused evaluation's own when the state is the one it
        computed last (an accepted step's), else expanded from the free DOFs."""
        last = self._balance.last if self._balance is not None else None
        if last is not None and last[0] is q and last[1] is v:
            return last[2], last[3], last[4]
        return self.model.expand(q, t, v, a)

    def force_inertia(self, t, q, v, a):
        """(g, M a) from one pass over the model (the integrators' optional fused hook)."""
        t0 = time.perf_counter()
        r, ma = self.model.residual_inertia(t, q, v, a)
        self.t_force += time.perf_counter() - t0
        self.n_force += 1
        return r, ma

    def iteration_matrix(self, t, q, v, cM, cC, cK):
        """cM M + cC C + cK K assembled by the model (6×6 node blocks, block tridiagonal)."""
        t0 = time.perf_counter()
        S = self.model.iteration_matrix(t, q, v, cM, cC, cK)
        self.t_tangent += time.perf_counter() - t0
        self.n_tangent += 1
        return S

    def _tangent(self, t, q, v):
        key = self._key
        if key is not None and key[0] == t and np.array_equal(key[1], q) and np.array_equal(key[2], v):
            return self._KC
        t0 = time.perf_counter()
        self._KC = self.model.tangent(t, q, v)
        self.t_tangent += time.perf_counter() - t0
        self.n_tangent += 1
        self._key = (t, q.copy(), v.copy())
        return self._KC

    def tangent_stiffness(self, t, q, v):
        return self._tangent(t, q, v)[0]

    def tangent_damping(self, t, q, v):
        return self._tangent(t, q, v)[1]


__all__ = ["FEProblem"]
