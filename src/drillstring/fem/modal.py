"""Modes, Campbell diagram and critical speeds of the linearized string.

About a state (usually the static equilibrium: its axial force stiffens or softens the
lateral modes through K_G, the contact points it found act as springs), the free vibration
is M q̈ + (C + Ω G) q̇ + K q = 0. Without spin and damping the modes come from the symmetric
problem K φ = ω² M φ (shift-invert Lanczos); with spin the gyroscopic coupling makes the
problem quadratic and it is solved in first-order form

    [0  I; −K  −D] x = λ [I  0; 0  M] x,   D = C + Ω G,   x = (φ, λφ),

by shift-invert Arnoldi on the operator (A − σB)⁻¹B, which needs only one sparse LU of
K + σD + σ²M. Each mode is labelled by where its kinetic energy sits (axial, torsional,
lateral) and, for lateral modes, by the sense of its orbit: forward whirl turns with the
spin (from h towards r, positively about t), backward against it.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import CaseError, ConvergenceError

log = logging.getLogger(__name__)

DENSE_LIMIT = 400   # below this many unknowns a dense eigen-solve is faster and exact


@dataclass(frozen=True)
class Modes:
    """Modes at one spin speed: ω (rad/s, ascending), damping ratio, kind, whirl, shapes (n, k)."""

    omega: np.ndarray
    damping: np.ndarray
    kind: np.ndarray      # "axial" | "torsional" | "lateral"
    whirl: np.ndarray     # "forward" | "backward" | "planar" (lateral at Ω = 0, or non-lateral)
    shapes: np.ndarray    # complex (n_free, k), displacement part
    unstable: int = 0     # eigenvalues with ω² < 0 (symmetric case: the state is past buckling)

    @property
    def frequency_hz(self):
        return self.omega / (2 * np.pi)


def _classify(shapes, dof_kind):
    """Energy share per DOF kind and orbit sense per mode."""
    a2 = np.abs(shapes) ** 2
    share = {k: a2[dof_kind == k].sum(axis=0) for k in ("axial", "torsional", "lateral", "bending")}
    lat = share["lateral"] + share["bending"]
    tot = share["axial"] + share["torsional"] + lat + 1e-300
    kinds = np.where(lat / tot > 0.5, "lateral",
                     np.where(share["axial"] >= share["torsional"], "axial", "torsional"))
    return kinds


def _whirl(shapes, v_idx, w_idx, kinds):
    pv = shapes[v_idx]
    pw = shapes[w_idx]
    s = np.sum(np.imag(pv * np.conj(pw)), axis=0)
    norm = 0.5 * np.sum(np.abs(pv) ** 2 + np.abs(pw) ** 2, axis=0) + 1e-300
    r = s / norm
    return np.where(kinds != "lateral", "planar",
                    np.where(r > 0.05, "forward", np.where(r < -0.05, "backward", "planar")))


def solve_modes(K, M, n_modes, G=None, spin=0.0, C=None, sigma=0.0, dof_kind=None, v_idx=None, w_idx=None,
                min_omega=0.0, quadratic=False):
    """Lowest ``n_modes`` modes of M q̈ + (C + spin·G) q̇ + K q = 0 (matrices sparse, n×n).

    Modes with ω ≤ ``min_omega`` (rad/s) are dropped: rigid-body modes of a free structure.
    ``quadratic`` uses the first-order solver even without spin or damping (a Campbell diagram
    then treats every speed alike; divergence modes, real λ, are left out at every speed).

    ``dof_kind`` (n,) labels each unknown ('axial', 'torsional', 'lateral', 'bending');
    v_idx / w_idx index the (v, w) unknowns of common nodes, for the whirl sense.
    """
    n = K.shape[0]
    if n_modes < 1:
        raise CaseError("modal.n_modes", n_modes, ">= 1")
    n_modes = min(n_modes, n - 1)
    D = None
    if (G is not None and spin != 0.0) or C is not None or quadratic:
        D = sp.csr_matrix((n, n))
        if G is not None and spin != 0.0:
            D = D + spin * G
        if C is not None:
            D = D + C
    unstable = 0
    if D is None:
        om2, phi = _symmetric(K, M, n_modes, sigma)
        # a negative ω² is a divergence (buckling) mode: reported, its frequency shown as 0
        unstable = int(np.sum(om2 < -1e-9 * max(np.abs(om2).max(), 1e-300)))
        omega = np.sqrt(np.clip(om2, 0.0, None))
        zeta = np.zeros_like(omega)
        shapes = phi.astype(complex)
    else:
        lam, shapes = _quadratic(K, M, D, n_modes, sigma)
        omega = np.abs(lam.imag)
        zeta = -lam.real / np.maximum(np.abs(lam), 1e-300)
    order = np.argsort(omega)
    order = order[omega[order] > min_omega]
    omega, zeta, shapes = omega[order], zeta[order], shapes[:, order]
    if dof_kind is None:
        kinds = np.full(omega.size, "lateral")
        whirl = np.full(omega.size, "planar")
    else:
        kinds = _classify(shapes, np.asarray(dof_kind))
        whirl = _whirl(shapes, v_idx, w_idx, kinds) if D is not None else np.full(omega.size, "planar")
    return Modes(omega, zeta, kinds, whirl, shapes, unstable)


def _symmetric(K, M, k, sigma):
    n = K.shape[0]
    if n <= DENSE_LIMIT:
        w, v = sla.eigh(K.toarray(), M.toarray())
        return w[:k], v[:, :k]
    try:
        v0 = np.random.default_rng(0).standard_normal(K.shape[0])  # reproducible runs
        w, v = spla.eigsh(K.tocsc(), k=k, M=M.tocsc(), sigma=sigma, which="LM", v0=v0)
    except (RuntimeError, spla.ArpackNoConvergence) as exc:   # singular shift or no convergence
        raise ConvergenceError(f"modal: symmetric eigen-solve failed ({exc})") from exc
    o = np.argsort(w)
    return w[o], v[:, o]


def _quadratic(K, M, D, k, sigma):
    n = K.shape[0]
    if n <= DENSE_LIMIT:
        Kd, Dd, Md = K.toarray(), D.toarray(), M.toarray()
        # Fan–Lin–Van Dooren scaling λ = ω₀ s, ω₀ = √(‖K‖/‖M‖): the pencil's blocks get equal
        # norms, otherwise QZ loses ~6 digits on a string (‖K‖/‖M‖ ~ 1e12)
        w0 = np.sqrt(np.linalg.norm(Kd, 1) / max(np.linalg.norm(Md, 1), 1e-300))
        I = np.eye(n)
        Z = np.zeros((n, n))
        A = np.block([[Z, I], [-Kd / w0**2, -Dd / w0]])
        B = np.block([[I, Z], [Z, Md]])
        s_, X = sla.eig(A, B)
        lam = w0 * s_
        keep = np.isfinite(lam) & (lam.imag > 0)
        lam, X = lam[keep], X[:, keep]
        o = np.argsort(np.abs(lam.imag))[:k]
        return lam[o], X[:n, o]
    Ks = (K + sigma * D + sigma**2 * M).tocsc()
    lu = spla.splu(Ks)
    Mm = M.tocsr()
    Dsm = (D + sigma * M).tocsr()

    def op(y):
        y1, y2 = y[:n], y[n:]
        b1, b2 = y1, Mm @ y2
        x1 = -lu.solve(np.asarray(b2 + Dsm @ b1))
        x2 = b1 + sigma * x1
        return np.concatenate([x1, x2])

    L = spla.LinearOperator((2 * n, 2 * n), matvec=op, dtype=complex if np.iscomplexobj(Ks.data) else float)
    try:
        # a fixed start vector makes runs reproducible (ARPACK's default is random); tol 1e-13:
        # the highest requested mode has the smallest shifted-inverse eigenvalue, so its
        # frequency is the least accurate — at 1e-10 it drifted ~1e-9 from run to run
        v0 = np.random.default_rng(0).standard_normal(2 * n)
        mu, X = spla.eigs(L, k=min(2 * k + 2, 2 * n - 2), which="LM", tol=1e-13, v0=v0)
    except spla.ArpackNoConvergence as exc:
        raise ConvergenceError(f"modal: gyroscopic eigen-solve did not converge ({exc})") from exc
    lam = sigma + 1.0 / mu
    keep = lam.imag > 0
    lam, X = lam[keep], X[:, keep]
    o = np.argsort(np.abs(lam.imag))[:k]
    return lam[o], X[:n, o]


def negative_eigenvalues(K, rtol: float = 1e-8) -> int:
    """How many eigenvalues of the symmetric stiffness K are negative (the state is past
    buckling when any is), by Sylvester's law of inertia: the signs of the pivots of an
    LDLᵀ-like factorization without row exchanges (SuperLU, natural order, no pivoting; the
    string's K is block-banded, so this costs one banded factorization). Independent of how
    many modes are asked for: a Lanczos solve near 0 misses a divergence mode further away.
    Pivots below ``-rtol`` times the largest count (round-off of a zero mode does not).
    Returns -1 when K cannot be factorized that way (a zero pivot)."""
    try:
        lu = spla.splu(sp.csc_matrix(K), permc_spec="NATURAL", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
    except RuntimeError:
        return -1
    d = lu.U.diagonal()
    return int(np.sum(d < -rtol * np.abs(d).max()))


@dataclass(frozen=True)
class Campbell:
    """Natural frequencies (rad/s) over spin speeds (rad/s): omega[i_speed, i_branch].

    Branches are tracked by mode shape (:func:`track_modes`), not by frequency order: branch
    ``j`` is the mode that is ``j``-th in frequency at the first speed, followed from speed to
    speed by its shape. ``mac`` (n_speeds, n_branches) is the modal assurance criterion between
    the shape at a speed and at the speed before (1 at the first speed).
    """

    spin: np.ndarray
    omega: np.ndarray
    kind: np.ndarray
    whirl: np.ndarray
    mac: np.ndarray | None = None


def mac_matrix(a, b):
    """Modal assurance criterion |a_jᴴ b_k|² / (|a_j|² |b_k|²) between the columns of a and b."""
    num = np.abs(np.conj(a).T @ b) ** 2
    den = np.outer(np.sum(np.abs(a) ** 2, axis=0), np.sum(np.abs(b) ** 2, axis=0))
    return num / np.maximum(den, 1e-300)


def track_modes(omegas, shapes):
    """Order the modes of each speed so that column j follows one mode by its shape.

    ``omegas[i]`` (k_i,) and ``shapes[i]`` (n, k_i) are the modes at speed i in frequency
    order. At each speed the modes are matched to those of the speed before by maximizing the
    summed MAC (Hungarian assignment); a small frequency-distance term breaks ties between the
    two shapes of a degenerate pair (forward and backward whirl at zero spin span the same
    plane, so their MAC alone cannot tell them apart). Returns, per speed, the permutation of
    its modes and the MAC of each match.
    """
    from scipy.optimize import linear_sum_assignment
    k = min(len(o) for o in omegas)
    perms = [np.arange(k)]
    macs = [np.ones(k)]
    prev_phi, prev_om = shapes[0][:, :k], omegas[0][:k]
    for om, phi in zip(omegas[1:], shapes[1:]):
        m = mac_matrix(prev_phi, phi)                      # (k, k_i)
        scale = np.maximum(np.abs(prev_om), 1e-9)[:, None]
        cost = -m + 0.1 * np.abs(om[None, :] - prev_om[:, None]) / scale
        rows, cols = linear_sum_assignment(cost)
        perm = np.empty(k, int)
        perm[rows] = cols
        perms.append(perm)
        macs.append(m[np.arange(k), perm])
        prev_phi, prev_om = phi[:, perm], om[perm]
    return perms, macs


def campbell(K, M, G, spins, n_modes, C=None, sigma=0.0, dof_kind=None, v_idx=None, w_idx=None,
             min_omega=0.0, extra: int = 4):
    """Campbell diagram: modes at each spin speed (rad/s), branches tracked by shape (MAC).

    ``extra`` more modes than asked are solved at each speed, so that a branch of the first
    ``n_modes`` whose frequency rises past a neighbour's is still found among them.
    """
    om, kd, wh, sh = [], [], [], []
    for s in np.asarray(spins, float):
        m = solve_modes(K, M, n_modes + extra, G=G, spin=float(s), C=C, sigma=sigma, dof_kind=dof_kind,
                        v_idx=v_idx, w_idx=w_idx, min_omega=min_omega, quadratic=True)
        om.append(m.omega); kd.append(m.kind); wh.append(m.whirl); sh.append(m.shapes)
    perms, macs = track_modes(om, sh)
    k = min(n_modes, len(perms[0]))
    pick = lambda xs: np.array([x[p[:k]] for x, p in zip(xs, perms)])
    return Campbell(np.asarray(spins, float), pick(om), pick(kd), pick(wh), np.array([m[:k] for m in macs]))


def energy_share(shapes, mass_diag, mask):
    """Share of each mode's kinetic energy (diagonal-mass estimate) in the DOFs where ``mask``."""
    e = np.asarray(mass_diag)[:, None] * np.abs(shapes) ** 2
    return e[np.asarray(mask)].sum(axis=0) / np.maximum(e.sum(axis=0), 1e-300)


def critical_speeds(cd: Campbell, orders=(1.0,)):
    """Spin speeds where an excitation order × spin crosses a natural frequency.

    Each branch (a mode tracked by its shape, :func:`campbell`) is scanned for sign changes of ω_j(Ω) − kΩ and
    the crossing is found by linear interpolation between the sampled speeds. Returns a list of
    dicts with order, mode index, spin (rad/s), frequency (rad/s), kind and whirl.
    """
    out = []
    for k in orders:
        if k <= 0:
            raise CaseError("modal.orders", k, "> 0 (multiples of the spin speed)")
        g = cd.omega - k * cd.spin[:, None]
        for j in range(cd.omega.shape[1]):
            s = np.sign(g[:, j])
            idx = np.nonzero(s[:-1] * s[1:] < 0)[0]
            for i in idx:
                x0, x1 = cd.spin[i], cd.spin[i + 1]
                y0, y1 = g[i, j], g[i + 1, j]
                xs = x0 - y0 * (x1 - x0) / (y1 - y0)
                out.append({"order": float(k), "mode": j, "spin": float(xs), "omega": float(k * xs),
                            "kind": str(cd.kind[i, j]), "whirl": str(cd.whirl[i + 1, j])})
    return sorted(out, key=lambda d: d["spin"])


def dof_labels(model):
    """Kind of each free DOF of an :class:`~drillstring.fem.model.FEModel`, and (v, w) index pairs."""
    kinds_full = np.tile(np.array(["axial", "lateral", "lateral", "torsional", "bending", "bending"]),
                         model.n_nodes)
    free = model.free
    red = model.asm.reduced_index
    nodes = np.arange(model.n_nodes)
    v = red[nodes * 6 + 1]
    w = red[nodes * 6 + 2]
    ok = (v >= 0) & (w >= 0)
    return kinds_full[free], v[ok], w[ok]
