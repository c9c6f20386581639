"""The marine riser as a finite-element structure: the string's own beam element and FEModel.

The riser is a vertical chain of the 12-DOF Timoshenko elements of :mod:`drillstring.fem`
(:class:`~drillstring.fem.model.FEModel`: the same element, assembly, geometric stiffness from
the axial force and integrator interface as the drill string), from the tensioner (MD 0,
node 0) to the wellhead on the seabed (MD = length, the last node). A node sits on the still-
water line, so every element is wholly in air or in water. Node frames are the vertical
hole's (t down, h north, r east): lateral DOFs v, w are the north and east displacements.

Per element: axial mass ρ_s A_s + ρ_m A_i (steel and the mud inside), lateral mass that plus
the added mass C_a ρ_w A_o under water, effective weight (ρ_s A_s + ρ_m A_i − ρ_w A_o) g under
water and (ρ_s A_s + ρ_m A_i) g in air (buoyancy by the displaced sea water, the usual
effective-tension form). Supports: the wellhead holds u, v, w, θx (and θy, θz when the
bottom joint is fixed, or a rotational spring for a flex joint); the top hangs on the
tensioner (load −T₀ along the axis, a spring k_t when stroke-dependent), its lateral position
is the vessel's (prescribed offset and surge), θx held, θy, θz free (ball joint), fixed or on
a flex-joint spring.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..errors import CaseError
from ..fem.boundary import Prescribed, Supports, TX, TY, TZ, U, V, W
from ..fem.geometry import straight_line
from ..fem.loads import G_ACC
from ..fem.model import FEModel, Sections
from ..fem.section import area, polar_moment, second_moment, shear_coefficient
from ..sea.environment import Sea
from .spec import RiserSpec

log = logging.getLogger(__name__)


def node_mds(length: float, air_gap: float, element_length: float) -> np.ndarray:
    """Node MDs (m) from the top: elements of at most ``element_length``, a node at the water line."""
    parts = []
    if air_gap > 1e-9:
        parts.append(np.linspace(0.0, air_gap, max(1, int(np.ceil(air_gap / element_length - 1e-9))) + 1))
    wet = length - air_gap
    n = max(1, int(np.ceil(wet / element_length - 1e-9)))
    parts.append(np.linspace(air_gap, length, n + 1))
    return np.unique(np.concatenate(parts))


def _vessel_motion(offset: float, amplitude: float, period: float):
    """x(t) = offset + amplitude sin(2πt/T), with its rate and acceleration."""
    w = 2.0 * np.pi / period

    def motion(t: float):
        s, c = np.sin(w * t), np.cos(w * t)
        return offset + amplitude * s, amplitude * w * c, -amplitude * w * w * s
    return motion


@dataclass
class Riser:
    """A riser built from a :class:`RiserSpec` in a :class:`~drillstring.sea.environment.Sea`.

    Attributes: ``model`` (FEModel), ``md`` (node MDs from the top, m), ``z`` (node elevations
    above the still-water level, m), ``wet_length`` / ``dry_length`` (tributary lengths of each
    node under water and in air, m), ``top_tension`` T₀ (N), ``weight_air`` (N, steel only),
    ``effective_weight`` (N/m per element), ``bottom_tension`` (N).
    """

    spec: RiserSpec
    sea: Sea
    model: FEModel
    md: np.ndarray
    z: np.ndarray
    wet_length: np.ndarray
    dry_length: np.ndarray
    top_tension: float
    weight_air: float
    effective_weight: np.ndarray
    bottom_tension: float
    g: float

    @property
    def air_gap(self) -> float:
        return self.spec.length - self.sea.depth

    @property
    def n_nodes(self) -> int:
        return self.md.size

    def tension(self) -> np.ndarray:
        """Effective tension per element from equilibrium (N): T₀ less the weight above each element's middle."""
        L = np.diff(self.md)
        w = self.effective_weight
        above = np.concatenate([[0.0], np.cumsum(w * L)[:-1]]) + 0.5 * w * L
        return self.top_tension - above


def build_riser(spec: RiserSpec, sea: Sea, mud_density: float = 0.0, g: float = G_ACC,
                rayleigh=(0.0, 0.0), extra_terms=()) -> Riser:
    """The riser's FE model (see the module docstring). Raises CaseError on negative tension."""
    L = spec.length
    air = L - sea.depth
    if air < -1e-9:
        raise CaseError("sea.water_depth", sea.depth, f"at most the riser length {L:g} m")
    air = max(air, 0.0)
    md = node_mds(L, air, spec.element_length)
    xyz, frames = straight_line(md, inc=0.0)
    ne = md.size - 1
    Le = np.diff(md)
    mid = 0.5 * (md[1:] + md[:-1])
    wet_e = mid > air                                     # element under water
    od, id_ = spec.od, spec.id
    As, Ai, Ao = area(od, id_), np.pi * id_**2 / 4, np.pi * od**2 / 4
    rho_m = spec.mud_density if spec.mud_density is not None else mud_density
    E = np.full(ne, spec.E)
    G = E / (2.0 * (1.0 + spec.nu))
    I = np.full(ne, second_moment(od, id_))
    J = np.full(ne, polar_moment(od, id_))
    kap = np.full(ne, shear_coefficient(od, id_, spec.nu))
    m_ax = np.full(ne, spec.density * As + rho_m * Ai)
    m_lat = m_ax + wet_e * spec.added_mass_coefficient * sea.density * Ao
    weight = (m_ax - wet_e * sea.density * Ao) * g
    sec = Sections(E, G, np.full(ne, As), I, J, kap, m_ax, m_lat, spec.density * I, spec.density * J, weight,
                   np.full(ne, od), np.full(ne, id_), np.zeros(ne))
    weight_air = spec.density * As * g * L
    if spec.top_tension is not None:
        T0 = spec.top_tension
    else:
        T0 = (1.0 if spec.top_tension_factor is None else spec.top_tension_factor) * weight_air
    Tb = T0 - float(np.sum(weight * Le))
    if Tb < 0.0:
        raise CaseError("riser.top_tension", float(T0),
                        f"at least the riser's effective weight, {T0 - Tb:.6g} N, so that it stays in tension down "
                        f"to the wellhead (the bottom tension would be {Tb:.6g} N)")

    nn = md.size
    top, bot = 0, 6 * (nn - 1)
    fixed = [top + TX, bot + U, bot + V, bot + W, bot + TX]
    springs: dict[int, float] = {}
    for node, joint in ((top, spec.top_joint), (bot, spec.bottom_joint)):
        if joint == "fixed":
            fixed += [node + TY, node + TZ]
        elif joint != "free" and joint > 0:
            springs[node + TY] = springs[node + TZ] = float(joint)
    v = spec.vessel
    d = sea.direction
    on, oe = v.offset * np.cos(v.offset_direction), v.offset * np.sin(v.offset_direction)
    sn, se = v.surge_amplitude * np.cos(d), v.surge_amplitude * np.sin(d)
    prescribed = (Prescribed(top + V, _vessel_motion(on, sn, v.surge_period)),
                  Prescribed(top + W, _vessel_motion(oe, se, v.surge_period)))
    loads = {top + U: -T0}
    if spec.tensioner_stiffness > 0:
        springs[top + U] = spec.tensioner_stiffness
    supports = Supports(tuple(sorted(set(fixed))), prescribed, loads, springs)
    model = FEModel(xyz, frames, sec, supports, rayleigh=rayleigh, extra_terms=extra_terms, node_md=md)

    trib_lo = np.concatenate([[md[0]], 0.5 * (md[1:] + md[:-1])])
    trib_hi = np.concatenate([0.5 * (md[1:] + md[:-1]), [md[-1]]])
    wet_len = np.clip(trib_hi - np.maximum(trib_lo, air), 0.0, None)
    dry_len = (trib_hi - trib_lo) - wet_len
    log.info("riser: %d elements, air gap %.2f m, T0 = %.4g N, bottom tension %.4g N", ne, air, T0, Tb)
    return Riser(spec, sea, model, md, air - md, wet_len, dry_len, T0, weight_air, weight, Tb, g)


def rayleigh_for(riser: Riser, q_full, omegas, zeta: float):
    """Rayleigh (α, β) giving the modal damping ratio ``zeta`` at the two lateral modes nearest
    ``omegas`` (rad/s) of the riser about the state ``q_full``.

    The lateral stiffness of a tensioned riser is mostly geometric (P K_G), which Rayleigh's
    β K₀ does not see; so the ratios are solved with each mode's own modal mass m_i = φᵀMφ and
    elastic stiffness k_i = φᵀK₀φ: ζ_i = (α m_i + β k_i)/(2 ω_i m_i) exactly at both modes.
    """
    w, phi, idx = plane_modes(riser, q_full, n_modes=40)
    picks = sorted({int(np.argmin(np.abs(w - om))) for om in omegas})
    if len(picks) == 1:
        return 2.0 * zeta * w[picks[0]], 0.0
    K0 = riser.model.linear_stiffness().toarray()[np.ix_(idx, idx)]
    M = riser.model.mass().toarray()[np.ix_(idx, idx)]
    rows, rhs = [], []
    for i in picks[:2]:
        p = phi[:, i]
        mi, ki = p @ M @ p, p @ K0 @ p
        rows.append([mi, ki])
        rhs.append(2.0 * zeta * w[i] * mi)
    a, b = np.linalg.solve(np.array(rows), np.array(rhs))
    return float(max(a, 0.0)), float(max(b, 0.0))


def plane_dofs(model: FEModel) -> np.ndarray:
    """Free DOFs (reduced numbering) of the north bending plane (v, θz) of every node."""
    red = model.asm.reduced_index
    nodes = np.arange(model.n_nodes)
    idx = np.concatenate([red[nodes * 6 + V], red[nodes * 6 + TZ]])
    return np.sort(idx[idx >= 0])


def plane_modes(riser: Riser, q_full, n_modes: int = 10):
    """Lateral natural frequencies (rad/s, ascending) and shapes of one bending plane about a state.

    The two lateral planes of a vertical riser have the same modes (uncoupled without spin):
    the north plane (v, θz) alone is solved, dense (a riser has a few hundred DOFs). The
    stiffness is K₀ + Σ P K_G with the axial forces P of ``q_full``.
    """
    model = riser.model
    P = model.axial_forces(q_full)
    idx = plane_dofs(model)
    K = model.linear_stiffness(P).toarray()[np.ix_(idx, idx)]
    M = model.mass().toarray()[np.ix_(idx, idx)]
    om2, phi = sla.eigh(K, M)
    k = min(n_modes, om2.size)
    return np.sqrt(np.clip(om2[:k], 0.0, None)), phi[:, :k], idx


__all__ = ["Riser", "build_riser", "mode_shapes", "node_mds", "plane_modes", "plane_dofs", "rayleigh_for"]


def mode_shapes(riser: Riser, q_full, n_modes: int = 4):
    """(frequencies (Hz), lateral shapes (nn, n) of the north plane, zero at held nodes)."""
    w, phi, idx = plane_modes(riser, q_full, n_modes)
    red = riser.model.asm.reduced_index
    vdof = red[np.arange(riser.n_nodes) * 6 + V]
    pos = np.searchsorted(idx, vdof)
    shapes = np.zeros((riser.n_nodes, phi.shape[1]))
    ok = vdof >= 0
    shapes[ok] = phi[pos[ok]]
    return w / (2 * np.pi), shapes
