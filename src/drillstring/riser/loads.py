"""Sea loads on the riser's nodes, as extra terms of its FE model.

Each node carries the load of its tributary length (half of each adjacent element), split
into the part under water (Morison) and the part in air (wind): the lumping the string's own
fluid drag uses (:mod:`drillstring.fem.loads`).

* :class:`MorisonLoad` (``[sea].loads = "physical"``): f = ℓ_wet [½ρC_d D |u − ẋ|(u − ẋ) +
  ρ C_m A u̇] + ℓ_dry K₁K₂ α D |v_w − ẋ|(v_w − ẋ), u, u̇ the water's velocity and acceleration
  (waves + current) at the node, v_w the wind; its Jacobian ∂f/∂ẋ is the hydrodynamic damping.
  The added mass −ρ C_a A ẍ is in the riser's mass matrix.
* :class:`PaperLoad` (``"paper"``, seed 003 eq. 5): f = A(z) sin ωt along the sea's direction,
  A(z) per metre from :func:`paper_amplitude` (eqs. 1–4), no dependence on the riser's motion.
* :class:`TensionerHeave`: the vessel's heave seen through a tensioner of stiffness k_t,
  f_u = k_t u_vessel(t) on the top node's axial DOF.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..sea.loads import current_drag, morison, morison_peak, wind_force_per_length
from ..sea.spec import SeaSpec
from ..sea.waves import CalmSea, wavenumber


def _lateral_dofs(n_nodes: int):
    nodes = np.arange(n_nodes)
    return nodes * 6 + 1, nodes * 6 + 2


@dataclass
class MorisonLoad:
    """Waves, current and wind on the moving riser (relative velocities); see the module docstring."""

    riser: object
    spec: SeaSpec
    v_reg: float = 1e-4     # m/s: regularizes |u − ẋ| (a hundredth of a mm/s against currents of m/s)

    def __post_init__(self):
        r = self.riser
        self._dv, self._dw = _lateral_dofs(r.n_nodes)
        self._wet = np.nonzero(r.wet_length > 0)[0]
        self._dry = np.nonzero(r.dry_length > 0)[0]

    def node_forces(self, t, v_full):
        """Nodal forces (nn, 2) (N, north/east) and ∂f/∂ẋ (nn, 2, 2) at time t and riser velocity v_full."""
        r, s = self.riser, self.spec
        nn = r.n_nodes
        xd = np.stack([v_full[self._dv], v_full[self._dw]], axis=1)
        f = np.zeros((nn, 2))
        J = np.zeros((nn, 2, 2))
        i = self._wet
        u, ud = r.sea.water(r.z[i], t)
        fw, Jw = morison(u, ud, xd[i], r.spec.od, r.sea.density, s.morison.cd, s.morison.cm - 1.0, self.v_reg)
        f[i] += r.wet_length[i, None] * fw
        J[i] += r.wet_length[i, None, None] * Jw
        j = self._dry
        if j.size and s.wind.speed != 0.0:
            # wind as drag with C_d = K1 K2 and ½ρ_air = α (seed 003 eqs. 1–2), relative velocity
            cd_rho = 2.0 * s.wind.k1 * s.wind.k2 * s.wind.alpha
            vw = np.broadcast_to(s.wind.speed * r.sea.unit, (j.size, 2))
            fa, Ja = morison(vw, np.zeros_like(vw), xd[j], r.spec.od, 1.0, cd_rho, -1.0, self.v_reg)
            f[j] += r.dry_length[j, None] * fa
            J[j] += r.dry_length[j, None, None] * Ja
        return f, J

    def force_entries(self, t, q_full, v_full):
        f, _ = self.node_forces(t, v_full)
        return np.concatenate([self._dv, self._dw]), np.concatenate([f[:, 0], f[:, 1]])

    def evaluate(self, t, q_full, v_full):
        f, J = self.node_forces(t, v_full)
        n = q_full.size
        fx = np.zeros(n)
        fx[self._dv], fx[self._dw] = f[:, 0], f[:, 1]
        rows = np.concatenate([self._dv, self._dv, self._dw, self._dw])
        cols = np.concatenate([self._dv, self._dw, self._dv, self._dw])
        vals = np.concatenate([J[:, 0, 0], J[:, 0, 1], J[:, 1, 0], J[:, 1, 1]])
        return fx, None, sp.csr_matrix((vals, (rows, cols)), shape=(n, n))


def paper_amplitudes(riser, spec: SeaSpec, decay_length: float | None = None):
    """Seed 003 §2.1: the amplitudes per metre (N/m) at each riser node, in air and in water (eqs. 1–4).

    In air the wind, K₁K₂ α v² D (eqs. 1–2); in water the current, ½ d C_d ρ U(z)² (eq. 4),
    plus the wave's Morison force at its largest over a cycle (eq. 3,
    :func:`~drillstring.sea.loads.morison_peak`) with the linear-wave amplitudes
    u₀ = (πH/T) f(z), u̇₀ = (2π²H/T²) f(z), f(z) = cosh k(z+h)/sinh kh (z clamped to ≤ 0). k
    comes from the dispersion relation unless ``decay_length`` (m) is given, which sets
    k = 2π/decay_length (the paper's 3 m, to measure what that choice would change). A node on
    the water line carries both, each on its part of the tributary length.
    """
    r = riser
    D, rho = r.spec.od, r.sea.density
    zz = np.minimum(r.z, 0.0)
    air = np.full(r.n_nodes, float(wind_force_per_length(spec.wind.speed, D, spec.wind.k1, spec.wind.k2,
                                                         spec.wind.alpha)))
    water = current_drag(r.sea.current.speed(zz), D, rho, spec.morison.cd)
    w = spec.wave
    if w.model != "none" and w.height > 0:
        k = (wavenumber(2 * np.pi / w.period, r.sea.depth, r.g) if decay_length is None
             else 2 * np.pi / decay_length)
        h = r.sea.depth
        f = (np.exp(k * zz) + np.exp(-k * (zz + 2 * h))) / (1.0 - np.exp(-2 * k * h))
        u0 = np.pi * w.height / w.period * f
        ud0 = 2 * np.pi**2 * w.height / w.period**2 * f
        water = water + morison_peak(u0, ud0, D, rho, spec.morison.cd, spec.morison.cm)
    return air, water


def paper_amplitude(riser, spec: SeaSpec, decay_length: float | None = None) -> np.ndarray:
    """The amplitude per metre (N/m) at each node: the wind above the still-water level, the
    water's load at and below it (:func:`paper_amplitudes`)."""
    air, water = paper_amplitudes(riser, spec, decay_length)
    return np.where(riser.z > 0.0, air, water)


@dataclass
class PaperLoad:
    """F = A sin ωt (seed 003 eq. 5) on every node: A(z) ℓ along the sea's direction, ω = 2π/T."""

    riser: object
    spec: SeaSpec
    decay_length: float | None = None

    def __post_init__(self):
        r = self.riser
        self._dv, self._dw = _lateral_dofs(r.n_nodes)
        air, water = paper_amplitudes(r, self.spec, self.decay_length)       # N/m
        self.amplitude = np.where(r.z > 0.0, air, water)
        self.nodal = air * r.dry_length + water * r.wet_length                # N
        T = self.spec.wave.period
        self.omega = 2.0 * np.pi / T

    @property
    def total(self) -> float:
        """A of eq. 5 (N): the amplitude summed over the riser."""
        return float(np.sum(self.nodal))

    def node_forces(self, t, v_full=None):
        f = np.sin(self.omega * t) * self.nodal[:, None] * self.riser.sea.unit
        return f, np.zeros((f.shape[0], 2, 2))

    def force_entries(self, t, q_full, v_full):
        f, _ = self.node_forces(t)
        return np.concatenate([self._dv, self._dw]), np.concatenate([f[:, 0], f[:, 1]])

    def evaluate(self, t, q_full, v_full):
        dofs, vals = self.force_entries(t, q_full, v_full)
        fx = np.zeros(q_full.size)
        fx[dofs] = vals
        return fx, None, None


@dataclass
class TensionerHeave:
    """k_t u_vessel(t) on the top's axial DOF (u down positive: a heave up is u_vessel < 0)."""

    stiffness: float
    amplitude: float
    period: float

    def force_entries(self, t, q_full, v_full):
        u_vessel = -self.amplitude * np.sin(2 * np.pi * t / self.period)
        return np.array([0]), np.array([self.stiffness * u_vessel])

    def evaluate(self, t, q_full, v_full):
        fx = np.zeros(q_full.size)
        d, v = self.force_entries(t, q_full, v_full)
        fx[d] = v
        return fx, None, None


def static_current_loads(riser, spec: SeaSpec) -> dict[int, float]:
    """Nodal loads (full DOF → N) of the steady current and wind on the riser at rest (no waves)."""
    calm = type(riser.sea)(riser.sea.depth, riser.sea.density, riser.sea.direction, CalmSea(),
                           riser.sea.current, riser.sea.wind_speed)
    r = type(riser)(**{**riser.__dict__, "sea": calm})
    f, _ = MorisonLoad(r, spec).node_forces(0.0, np.zeros(riser.n_nodes * 6))
    dv, dw = _lateral_dofs(riser.n_nodes)
    out = {}
    for k in range(riser.n_nodes):
        if f[k, 0]:
            out[int(dv[k])] = float(f[k, 0])
        if f[k, 1]:
            out[int(dw[k])] = float(f[k, 1])
    return out


__all__ = ["MorisonLoad", "PaperLoad", "TensionerHeave", "paper_amplitude", "paper_amplitudes", "static_current_loads"]
