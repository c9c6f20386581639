"""Distributed torsional model of a drill string: linear finite elements in twist along MD.

Unknowns: the rotation angle phi_i (rad) of each node, node 0 at the surface, node n at the bit.
Per element e (length L_e, shear stiffness G_e J_e, rotary inertia per metre rho_e J_e):

    K_e = G J / L [[1, -1], [-1, 1]],   M_e = rho J L / 6 [[2, 1], [1, 2]]   (or lumped rho J L / 2)

Friction (see ``friction``) and optional viscous damping c_v (N*m*s/rad per metre) act at the
nodes with the capacities of the adjacent half-elements (trapezoidal quadrature along MD). The bit
is off bottom: a free end. The top is either an imposed speed (node 0 eliminated) or a PI top drive
(node 0 a degree of freedom carrying the drive inertia and the motor torque).

The model implements ``drillstring.integrators.SecondOrderProblem``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from drillstring.errors import CaseError
from drillstring.torsion.friction import (SoftStringFriction, friction_torque,
                                          static_capacity_per_metre)
from drillstring.torsion.topdrive import ImposedSpeed, PITopDrive


@dataclass(frozen=True)
class TorsionString:
    """Element data along MD (SI).

    node_md (n+1,) m; GJ (n,) N*m^2/rad; rhoJ (n,) kg*m (rotary inertia per metre); capacity (n,)
    static friction torque per metre N*m/m; damping (n,) viscous torque per metre and rad/s.
    """

    node_md: np.ndarray
    GJ: np.ndarray
    rhoJ: np.ndarray
    capacity: np.ndarray
    damping: np.ndarray

    @property
    def length(self) -> np.ndarray:
        return np.diff(self.node_md)

    @property
    def n_elements(self) -> int:
        return self.GJ.size

    def nodal(self, per_metre: np.ndarray) -> np.ndarray:
        """Lump a per-metre element quantity onto the nodes (half of each adjacent element)."""
        half = 0.5 * per_metre * self.length
        out = np.zeros(self.n_elements + 1)
        out[:-1] += half
        out[1:] += half
        return out


def _per_element(name, value, n):
    arr = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()
    if not np.all(np.isfinite(arr)):
        raise CaseError(name, value, "finite values, one per element")
    return arr


def string_from_arrays(md, od, id, G, rho, inclination, mu, g: float = 9.80665,
                       viscous_damping=0.0) -> TorsionString:
    """Build the element data from plain arrays.

    md: node measured depths (n+1,) increasing from the surface (m); od, id: outer and inner
    diameters per element (m); G: shear modulus per element (Pa); rho: steel density per element
    (kg/m^3); inclination: per node (n+1,) in rad, averaged onto elements; mu: static friction
    coefficient, scalar or per element; g: gravity (m/s^2); viscous_damping: c_v per element or
    scalar (N*m*s/rad per m).
    """
    md = np.asarray(md, dtype=float)
    if md.ndim != 1 or md.size < 2 or not np.all(np.diff(md) > 0.0):
        raise CaseError("torsion.md", md, "at least two node MDs, strictly increasing (m)")
    n = md.size - 1
    od, id_, G, rho = (_per_element(k, v, n) for k, v in
                       (("torsion.od", od), ("torsion.id", id), ("torsion.G", G), ("torsion.rho", rho)))
    if np.any(od <= 0.0) or np.any(id_ < 0.0) or np.any(id_ >= od):
        raise CaseError("torsion.od/id", (od, id_), "0 <= ID < OD for every element")
    if np.any(G <= 0.0) or np.any(rho <= 0.0):
        raise CaseError("torsion.G/rho", (G, rho), "positive shear modulus and density")
    inc = np.broadcast_to(np.asarray(inclination, dtype=float), (n + 1,))
    if not np.all(np.isfinite(inc)):
        raise CaseError("torsion.inclination", inclination, "finite angles (rad), one per node")
    area = 0.25 * np.pi * (od ** 2 - id_ ** 2)
    J = np.pi / 32.0 * (od ** 4 - id_ ** 4)
    inc_e = 0.5 * (inc[:-1] + inc[1:])
    mu = _per_element("torsion.mu", mu, n)
    if np.any(mu < 0.0):
        raise CaseError("torsion.mu", mu, "friction coefficients >= 0")
    cap = static_capacity_per_metre(mu, inc_e, rho, area, 0.5 * od, g)
    damping = _per_element("torsion.viscous_damping", viscous_damping, n)
    if np.any(damping < 0.0):
        raise CaseError("torsion.viscous_damping", viscous_damping, "values >= 0")
    return TorsionString(md, G * J, rho * J, cap, damping)


def segment_nodes(lengths, max_element: float) -> tuple[np.ndarray, np.ndarray]:
    """Node MDs for consecutive segments (top down) with elements no longer than ``max_element``.

    Returns (node_md (n+1,), segment index per element (n,)); segment ends are always nodes.
    """
    lengths = np.asarray(lengths, dtype=float)
    if np.any(lengths <= 0.0):
        raise CaseError("torsion.segments.length", lengths, "positive lengths (m)")
    if not max_element > 0.0:
        raise CaseError("torsion.element_length", max_element, "a length > 0 m")
    mds, seg = [np.zeros(1)], []
    top = 0.0
    for i, L in enumerate(lengths):
        k = max(1, int(np.ceil(L / max_element - 1e-9)))
        mds.append(top + L * np.arange(1, k + 1) / k)
        seg.extend([i] * k)
        top += L
    return np.concatenate(mds), np.array(seg)


class _Tridiagonal:
    """Fixed CSC pattern of a symmetric tridiagonal matrix, filled from (diagonal, off-diagonal)."""

    def __init__(self, n: int):
        i = np.arange(n)
        rows = np.concatenate([i, i[1:], i[:-1]])
        cols = np.concatenate([i, i[:-1], i[1:]])
        T = sp.csc_matrix((np.arange(1, rows.size + 1, dtype=float), (rows, cols)), shape=(n, n))
        T.sort_indices()
        self._perm = T.data.astype(int) - 1
        self._indices, self._indptr, self.n = T.indices.copy(), T.indptr.copy(), n

    def build(self, diag: np.ndarray, off: np.ndarray) -> sp.csc_matrix:
        data = np.concatenate([diag, off, off])[self._perm]
        return sp.csc_matrix((data, self._indices, self._indptr), shape=(self.n, self.n))


class TorsionModel:
    """Torsional string + friction + top boundary as a second-order problem M a + g(t, q, v) = 0.

    mass: "consistent" or "lumped" element mass; bit_inertia: a lumped rotary inertia at the bit
    node (kg*m^2). Unknowns: node angles (rad), node 0 excluded when the surface speed is imposed.
    """

    def __init__(self, string: TorsionString, friction: SoftStringFriction,
                 top: ImposedSpeed | PITopDrive, mass: str = "consistent",
                 bit_inertia: float = 0.0):
        if not (bit_inertia >= 0.0 and np.isfinite(bit_inertia)):
            raise CaseError("torsion.bit_inertia", bit_inertia, "a finite inertia >= 0 kg*m^2")
        if mass not in ("consistent", "lumped"):
            raise CaseError("torsion.mass", mass, "'consistent' or 'lumped'")
        if not isinstance(top, (ImposedSpeed, PITopDrive)):
            raise CaseError("torsion.top", type(top).__name__, "ImposedSpeed or PITopDrive")
        self.string, self.friction, self.top = string, friction, top
        n = string.n_elements
        L = string.length
        self._k = string.GJ / L                          # element torsional stiffness, N*m/rad
        kd = np.zeros(n + 1)
        kd[:-1] += self._k
        kd[1:] += self._k
        m = string.rhoJ * L                              # element rotary inertia, kg*m^2
        if mass == "consistent":
            md = np.zeros(n + 1)
            md[:-1] += m / 3.0
            md[1:] += m / 3.0
            mo = m / 6.0
        else:
            md = string.nodal(string.rhoJ)
            mo = np.zeros(n)
        self.imposed = isinstance(top, ImposedSpeed)
        md = md.copy()
        md[-1] += bit_inertia                             # lumped inertia at the free end
        if not self.imposed:
            md[0] += top.inertia
        self.capacity = string.nodal(string.capacity)      # N*m per node
        self.viscous = string.nodal(string.damping)       # N*m*s/rad per node
        self._M_row0 = np.zeros(n + 1)
        self._M_row0[0], self._M_row0[1] = md[0], mo[0]
        self._K_row0 = np.zeros(n + 1)
        self._K_row0[0], self._K_row0[1] = kd[0], -self._k[0]
        f = 1 if self.imposed else 0                      # first free node
        self._kd, self._ko = kd[f:], -self._k[f:]
        self._md, self._mo = md[f:], mo[f:]
        self._mo_top = mo[0]                              # inertia coupling of node 1 to node 0
        self.n_dof = n + 1 - f
        self._pattern = _Tridiagonal(self.n_dof)
        self._M = self._pattern.build(self._md, self._mo)
        self._K = self._pattern.build(self._kd, self._ko)

    # -- state helpers ------------------------------------------------------------------------
    def full(self, t: float, q: np.ndarray, v: np.ndarray, a: np.ndarray | None = None):
        """Angles, speeds (and accelerations) of all n+1 nodes, surface node included."""
        if not self.imposed:
            return q, v, a
        r = self.top.ramp
        af = None if a is None else np.concatenate(([r.accel(t)], a))
        return np.concatenate(([r.angle(t)], q)), np.concatenate(([r.omega(t)], v)), af

    def initial_state(self) -> tuple[np.ndarray, np.ndarray]:
        """String at rest and untwisted (the published start of the off-bottom runs)."""
        return np.zeros(self.n_dof), np.zeros(self.n_dof)

    def _elastic(self, phi_full: np.ndarray) -> np.ndarray:
        el = self._k * (phi_full[:-1] - phi_full[1:])
        g = np.zeros(phi_full.size)
        g[:-1] += el
        g[1:] -= el
        return g

    def _resistance(self, w_full: np.ndarray):
        """Friction + viscous torque at every node and its derivative in speed."""
        tau, dtau = friction_torque(w_full, self.capacity, self.friction)
        return tau + self.viscous * w_full, dtau + self.viscous

    # -- SecondOrderProblem -------------------------------------------------------------------
    def mass(self):
        return self._M

    def force(self, t, q, v):
        phi, w, _ = self.full(t, q, v)
        tau, _ = self._resistance(w)
        g = self._elastic(phi) + tau
        if self.imposed:
            g = g[1:]
            g[0] += self._mo_top * self.top.ramp.accel(t)
        else:
            g[0] -= self.top.motor_torque(t, q[0], v[0])[0]
        return g

    def _diagonals(self, t, q, v):
        """Tangent damping diagonal and the PI stiffness term on node 0."""
        _, w, _ = self.full(t, q, v)
        _, dtau = self._resistance(w)
        if self.imposed:
            return dtau[1:], 0.0
        _, dphi, domega = self.top.motor_torque(t, q[0], v[0])
        dtau = dtau.copy()
        dtau[0] -= domega
        return dtau, -dphi

    def tangent_stiffness(self, t, q, v):
        _, k0 = self._diagonals(t, q, v)
        kd = self._kd.copy()
        kd[0] += k0
        return self._pattern.build(kd, self._ko)

    def tangent_damping(self, t, q, v):
        c, _ = self._diagonals(t, q, v)
        return sp.diags(c, format="csc")

    def iteration_matrix(self, t, q, v, cM, cC, cK):
        """cM M + cC C + cK K assembled into the fixed tridiagonal pattern."""
        c, k0 = self._diagonals(t, q, v)
        diag = cM * self._md + cC * c + cK * self._kd
        diag[0] += cK * k0
        return self._pattern.build(diag, cM * self._mo + cK * self._ko)

    # -- outputs ------------------------------------------------------------------------------
    def element_torque(self, t, q, v=None) -> np.ndarray:
        """Torque carried by each element, G J (phi_i - phi_{i+1}) / L (N*m; positive = driving)."""
        phi, _, _ = self.full(t, q, q if v is None else v)
        return self._k * (phi[:-1] - phi[1:])

    def surface_torque(self, t, q, v, a) -> float:
        """Torque the surface applies to the string (N*m).

        PI top drive: the motor torque (what the drive reports). Imposed speed: the reaction at the
        surface node (its row of the full equation: inertia + elastic + friction).
        """
        if not self.imposed:
            return float(self.top.motor_torque(t, q[0], v[0])[0])
        phi, w, acc = self.full(t, q, v, a)
        tau0, _ = friction_torque(w[:1], self.capacity[:1], self.friction)
        return float(self._M_row0 @ acc + self._K_row0 @ phi + tau0[0] + self.viscous[0] * w[0])
