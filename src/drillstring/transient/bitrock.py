"""Bit–rock interaction laws as ``extra_terms`` of the FE model (seed 000 eq. 11).

The bit node's lateral motion is held (bit diameter = hole diameter); its axial DOF u (along
the hole tangent, + down-hole) and spin θx carry the weight on bit W and torque on bit T,
applied *on the string* as −W on u and −T on θx. Each law returns the force and its exact
derivatives (full-size sparse matrices) so Newton keeps its quadratic convergence.

:class:`RateIndependentBit` — the rock is a spring k with a dashpot c acting only while the bit
penetrates the rock surface x_r(t) = x_r0 + ROP·t:

    δ = u_b − x_r(t),   W = k h(δ) + c s(δ) δ̇  (W ≥ 0),   T = μ_b R_b W g(ω),
    g(ω) = [r + (1 − r) e^(−|ω|/ω_c)] tanh(ω/ω_reg),

h(δ) the penetration smoothed over the first δ_s (k δ²/(2δ_s) below δ_s, continuous slope),
s = min(δ/δ_s, 1). When the bit lifts off the rock (δ < 0) W = T = 0: bit bounce. The
velocity-weakening factor g (static level μ_b at ω → 0⁺, kinetic level r μ_b at speed) is
what lets a torsional stick-slip cycle appear.

:class:`RGDBit` — Richard, Germay & Detournay (2007), depth-of-cut law of a drag bit with N
blades. The depth of cut is the axial distance the bit advanced while it turned 2π/N,

    d = N [u_b(t) − u_b(t*)],   θ_b(t*) = θ_b(t) − 2π/N  (a state-dependent delay),

read from a history buffer of the bit's axial position against its (forward) spin angle.
W = ζ ε a h(d) + σ a l s(d), T = [ε a² h(d)/2 + μγ a σ a l s(d)/2] tanh(ω/ω_reg), zero for
d ≤ 0 (lost contact). The delay makes the axial and torsional motions regenerative: a bit
that bounced leaves a wavy bottom which the next blade meets. The spin angle θ_b is
:meth:`RGDBit.bit_angle` (the bit node's θx; with a motor below it ``transient.build.RotorRGDBit``
adds the rotor's turn). One delay only: the bottom a blade meets is the previous blade's passage,
even where a bounce lifted that passage above a deeper earlier one.
"""
from __future__ import annotations

import logging
import math

import numpy as np
import scipy.sparse as sp
from numba import njit

log = logging.getLogger(__name__)


class LazySparse:
    """A few (row, col, value) entries; the sparse matrix is only built when the tangent asks.

    The FE model calls ``evaluate`` for residuals too and drops the matrices there, so
    building them eagerly would cost more than the law itself.
    """

    def __init__(self, rows, cols, vals, n):
        self.rows, self.cols, self.vals, self.n = rows, cols, vals, n

    def tocsr(self):
        return sp.csr_matrix((self.vals, (self.rows, self.cols)), shape=(self.n, self.n))

    def toarray(self):
        return self.tocsr().toarray()


@njit(cache=True)
def _smooth_pos(x, ds):
    """h(x), h'(x), s(x), s'(x): smoothed positive part and its ramp (see module docstring)."""
    if x <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    if x >= ds:
        return x - 0.5 * ds, 1.0, 1.0, 0.0
    return x * x / (2.0 * ds), x / ds, x / ds, 1.0 / ds


@njit(cache=True)
def weakening(omega, r, omega_c, omega_reg):
    """g(ω) and g'(ω) of the rate-independent law."""
    e = math.exp(-abs(omega) / omega_c)
    lev = r + (1.0 - r) * e
    sign = 1.0 if omega > 0 else (-1.0 if omega < 0 else 0.0)
    dlev = -(1.0 - r) * e * sign / omega_c
    th = math.tanh(omega / omega_reg)
    return lev * th, dlev * th + lev * (1.0 - th * th) / omega_reg


@njit(cache=True)
def rate_independent_law(k, c, rop, x_r, mu_r, r, omega_c, omega_reg, ds, u, ud, om):
    """W, T and ∂W/∂u, ∂W/∂u̇, ∂T/∂u, ∂T/∂u̇, ∂T/∂ω of the rate-independent law (module
    docstring) with the rock surface at x_r (m) and mu_r = μ_b R_b (m); zeros off the rock."""
    delta = u - x_r
    ddot = ud - rop
    h, dh, s, dsd = _smooth_pos(delta, ds)
    W = k * h + c * s * ddot
    if W <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    dW_du = k * dh + c * dsd * ddot
    dW_dud = c * s
    g, dg = weakening(om, r, omega_c, omega_reg)
    return W, mu_r * W * g, dW_du, dW_dud, mu_r * g * dW_du, mu_r * g * dW_dud, mu_r * W * dg


# kinds of :meth:`compiled_law` (the fused residual of drillstring.transient.fused)
LAW_RATE_INDEPENDENT_BIT = 1
LAW_PI_TOP_DRIVE = 2


class _BitTerm:
    """Shared plumbing: DOF numbers, sparse Jacobians, last evaluated W and T."""

    def __init__(self, n_nodes):
        self.nf = 6 * n_nodes
        self.iu = 6 * (n_nodes - 1)
        self.ith = self.iu + 3
        self.last = (0.0, 0.0)

    def force_entries(self, t, q_full, v_full):
        """((u, θx) DOF numbers, (−W, −T)): the force of :meth:`evaluate` without its Jacobians
        (the residual's fast path)."""
        W, T = self._wob_tob_at(t, q_full, v_full)
        self.last = (W, T)
        return (self.iu, self.ith), (-W, -T)

    def _pack(self, W, T, Kvals, Cvals):
        """f and the lazy K, C of ``(i, j, value)`` entries, i, j: 0 = u, 1 = θx; zeros dropped."""
        f = np.zeros(self.nf)
        f[self.iu] = -W
        f[self.ith] = -T
        return f, self._lazy(Kvals), self._lazy(Cvals)

    def _lazy(self, entries):
        idx = (self.iu, self.ith)
        nz = [(idx[i], idx[j], val) for i, j, val in entries if val != 0.0]
        if not nz:
            return None
        rows, cols, vals = zip(*nz)
        return LazySparse(rows, cols, vals, self.nf)

    # default: no state
    def commit(self, t, q_full, v_full):
        pass

    def state_dict(self) -> dict:
        return {}

    def load_state(self, d: dict) -> None:
        pass


class RateIndependentBit(_BitTerm):
    """Spring–dashpot rock with a velocity-weakening torque law (module docstring)."""

    def __init__(self, n_nodes, k, c, rop, x_r0, mu_bit, radius, weakening_ratio, omega_c, omega_reg,
                 delta_s=1e-4, t0=0.0):
        super().__init__(n_nodes)
        self.k, self.c, self.rop, self.x_r0 = float(k), float(c), float(rop), float(x_r0)
        self.mu, self.R = float(mu_bit), float(radius)
        self.r, self.wc, self.wreg = float(weakening_ratio), float(omega_c), float(omega_reg)
        self.ds = float(delta_s)
        self.t0 = float(t0)

    @staticmethod
    def penetration_for(wob, k, delta_s):
        """Penetration δ (m) at which the smoothed spring carries ``wob`` (N) at rest."""
        if wob <= 0:
            return 0.0
        if wob >= 0.5 * k * delta_s:
            return wob / k + 0.5 * delta_s
        return np.sqrt(2.0 * wob * delta_s / k)

    def _law_params(self, t):
        """Parameters of :func:`rate_independent_law` at time t (the rock surface moves at ROP)."""
        return (self.k, self.c, self.rop, self.x_r0 + self.rop * (t - self.t0), self.mu * self.R, self.r,
                self.wc, self.wreg, self.ds)

    def wob_tob(self, t, u, ud, om):
        """W, T and ∂W/∂u, ∂W/∂u̇, ∂T/∂u, ∂T/∂u̇, ∂T/∂ω at bit state (u, u̇, ω) and time t."""
        return rate_independent_law(*self._law_params(t), float(u), float(ud), float(om))

    def compiled_law(self, t):
        """(kind, (u, θx) DOFs, parameters) of this law at time t for the fused residual."""
        return LAW_RATE_INDEPENDENT_BIT, (self.iu, self.ith), self._law_params(t)

    def _wob_tob_at(self, t, q_full, v_full):
        return self.wob_tob(t, float(q_full[self.iu]), float(v_full[self.iu]), float(v_full[self.ith]))[:2]

    def evaluate(self, t, q_full, v_full):
        u, ud, om = float(q_full[self.iu]), float(v_full[self.iu]), float(v_full[self.ith])
        W, T, dWu, dWud, dTu, dTud, dTom = self.wob_tob(t, u, ud, om)
        self.last = (W, T)
        return self._pack(W, T, ((0, 0, -dWu), (1, 0, -dTu)),
                          ((0, 0, -dWud), (1, 0, -dTud), (1, 1, -dTom)))


class RGDBit(_BitTerm):
    """Richard–Germay–Detournay depth-of-cut law with the blade delay (module docstring)."""

    def __init__(self, n_nodes, blades, radius, epsilon, zeta, sigma, wear_flat, mu_gamma, omega_reg,
                 d_smooth, history_s, dt):
        super().__init__(n_nodes)
        self.N = int(blades)
        self.a = float(radius)
        self.eps, self.zeta, self.sigma, self.lf = float(epsilon), float(zeta), float(sigma), float(wear_flat)
        self.mug, self.wreg, self.ds = float(mu_gamma), float(omega_reg), float(d_smooth)
        self.history_s = float(history_s)
        self.cap = int(np.ceil(history_s / dt)) + 4
        self._t = np.zeros(2 * self.cap)
        self._x = np.zeros(2 * self.cap)
        self._p = np.zeros(2 * self.cap)
        self._n = 0
        self.last_depth = 0.0

    # ---- steady drilling used to fill the history at the start -------------------------------
    def depth_for(self, wob):
        """Depth of cut per revolution d (m) of steady drilling at ``wob`` (N), ≥ 0."""
        a = self.a
        wf = self.sigma * a * self.lf
        kc = self.zeta * self.eps * a
        if wob <= 0:
            return 0.0
        if wob <= wf + kc * 0.5 * self.ds:   # inside the smoothing zone: solve numerically
            ds = np.linspace(0, self.ds * 4, 4001)
            Ws = np.array([self.wob_tob(d, 1.0)[0] for d in ds])
            return float(np.interp(wob, Ws, ds))
        return (wob - wf) / kc + 0.5 * self.ds

    def seed_history(self, t0, x0, phi0, omega0, depth):
        """Fill the buffer with steady drilling: spin ω₀, depth of cut ``depth`` per revolution."""
        n = self.cap
        ts = t0 - (n - 1 - np.arange(n)) * (self.history_s / (n - 1))
        rate = depth * omega0 / (2 * np.pi)          # ROP (m/s)
        self._t[:n] = ts
        self._x[:n] = x0 + rate * (ts - t0)
        self._p[:n] = phi0 + omega0 * (ts - t0)
        self._n = n

    def commit(self, t, q_full, v_full):
        if self._n == self._t.size:     # keep the newest cap samples (amortized O(1))
            k = self.cap
            self._t[:k] = self._t[self._n - k:self._n]
            self._x[:k] = self._x[self._n - k:self._n]
            self._p[:k] = self._p[self._n - k:self._n]
            self._n = k
        phi = self.bit_angle(t, q_full)
        prev = self._p[self._n - 1] if self._n else -np.inf
        self._t[self._n] = t
        self._x[self._n] = q_full[self.iu]
        self._p[self._n] = max(phi, prev)     # cutting needs forward rotation: monotone angle
        self._n += 1

    def state_dict(self) -> dict:
        n = self._n
        return {"t": self._t[:n].copy(), "x": self._x[:n].copy(), "p": self._p[:n].copy()}

    def load_state(self, d: dict) -> None:
        n = len(d["t"])
        self._t[:n], self._x[:n], self._p[:n] = d["t"], d["x"], d["p"]
        self._n = n

    def delayed(self, phi):
        """x(t*) and dx/dφ at the angle φ − 2π/N (history; the oldest sample below its range)."""
        n = self._n
        p, x = self._p[:n], self._x[:n]
        target = phi - 2 * np.pi / self.N
        i = int(np.searchsorted(p, target, side="right"))
        if i <= 0:
            i = 1
        if i >= n:
            i = n - 1
        dp = p[i] - p[i - 1]
        slope = (x[i] - x[i - 1]) / dp if dp > 1e-12 else 0.0
        if target <= p[0]:
            return x[0], 0.0
        if target >= p[-1]:
            return x[-1], 0.0
        return x[i - 1] + slope * (target - p[i - 1]), slope

    def wob_tob(self, d, om):
        a = self.a
        h, dh, s, dsd = _smooth_pos(d, self.ds)
        wf = self.sigma * a * self.lf
        W = self.zeta * self.eps * a * h + wf * s
        dW = self.zeta * self.eps * a * dh + wf * dsd
        th = math.tanh(om / self.wreg)
        Tq = 0.5 * self.eps * a * a * h + 0.5 * self.mug * a * wf * s
        dTq = 0.5 * self.eps * a * a * dh + 0.5 * self.mug * a * wf * dsd
        return W, Tq * th, dW, dTq * th, Tq * (1.0 - th * th) / self.wreg

    def bit_angle(self, t, q_full):
        """The bit's spin angle (rad) at time t: the bit node's θx (a subclass adds a motor's rotor).
        The blade history and its delay are on this angle, so ∂angle/∂θx must stay 1."""
        return float(q_full[self.ith])

    def _wob_tob_at(self, t, q_full, v_full):
        u, phi, om = float(q_full[self.iu]), self.bit_angle(t, q_full), float(v_full[self.ith])
        d = self.N * (u - self.delayed(phi)[0])
        self.last_depth = d
        return self.wob_tob(d, om)[:2]

    def evaluate(self, t, q_full, v_full):
        u, phi, om = float(q_full[self.iu]), self.bit_angle(t, q_full), float(v_full[self.ith])
        xs, slope = self.delayed(phi)
        d = self.N * (u - xs)
        W, T, dW, dT, dTom = self.wob_tob(d, om)
        self.last = (W, T)
        self.last_depth = d
        dd_du, dd_dphi = self.N, -self.N * slope
        return self._pack(W, T, ((0, 0, -dW * dd_du), (0, 1, -dW * dd_dphi),
                                 (1, 0, -dT * dd_du), (1, 1, -dT * dd_dphi)),
                          ((1, 1, -dTom),))


__all__ = ["RateIndependentBit", "RGDBit", "weakening", "rate_independent_law", "LazySparse",
           "LAW_RATE_INDEPENDENT_BIT", "LAW_PI_TOP_DRIVE"]
