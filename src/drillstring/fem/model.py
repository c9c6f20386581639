"""The finite-element drill string behind a small, drilling-agnostic interface.

The integrator sees only::

    model.n                       number of unknowns (free DOFs)
    model.mass()                  M (n×n CSR), constant
    model.residual(t, q, v)       r(t, q, v) (n,): everything but M a, so that M a + r = 0
    model.tangent(t, q, v)        (K, C) = (∂r/∂q, ∂r/∂v), both n×n CSR
    model.expand(q, t)            full-length (n_nodes*6) vector with prescribed/fixed DOFs

and, for the implicit integrators' hot loop, ``residual_inertia(t, q, v, a)`` → (r, M a) from
one pass over the elements and ``iteration_matrix(t, q, v, cM, cC, cK)`` → cM M + cC C + cK K
as node blocks (:class:`~drillstring.integrators.linalg.BlockTridiagonal`). Both run the
compiled kernels of :mod:`drillstring.fem.kernels` (chord-frame element matrices on their
nonzero pattern, one pass over elements and one over nodes).

q and v are the free DOFs, six per node in that node's hole frame (see
:mod:`drillstring.fem.geometry` for the formulation). Prescribed DOFs (an imposed top-drive
spin) are filled in from their motion at time t, and their acceleration enters r through the
mass coupling M_fp a_p.

r = f_int(q) + C₀ v + f_gyro(v) − f_gravity − f_loads − f_contact(q, v) − f_unbalance(q, v)
    − f_drag(v) + M_fp a_p(t) − Σ extra terms,

with f_int = Σ Tᵀ (K₀ + P K_G)(T q + d_geom − d_free) and P the element's axial force, from the
current state (``geometric="state"``: stress stiffening that follows the solution; the
tangent holds its exact derivative), from a given array, or left out. This P K_G d is the
usual stress-stiffening force, not the gradient of an energy: it is conservative only to
first order in P (use ``geometric="fixed"`` or ``"none"`` for exact energy balance checks).
C₀ = α M + β K₀ (Rayleigh). The gyroscopic force is Ω_e G_e v with Ω_e the element's mean
spin speed θ̇x. Bent housings (:class:`Bend`) add a d_free that turns with the spin angle.

Statics use ``static_residual(q, v_kin, λ)`` / ``static_tangent`` (no damping, gyroscopic or
drag forces; friction direction from an imposed velocity); modal analyses use
``linear_stiffness(P, contact_springs)``, ``mass()`` and ``gyroscopic_matrix()``.

Extra terms (bit–rock laws, top drives, riser contact) plug in without touching this class:
any object with ``evaluate(t, q_full, v_full) -> (f_full, K_full, C_full)`` (force *on* the
string and its sparse full-size Jacobians, or None) passed in ``extra_terms``. A term that acts on
a few DOFs may also give ``force_entries(t, q_full, v_full) -> (dofs, values)``, the same force
without Jacobians, which residual evaluations use instead (no full-size vectors per call).
"""
from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..errors import CaseError
from ..integrators.linalg import BlockTridiagonal
from . import elements as el
from .assembly import NDOF, Assembler
from .boundary import Supports
from .contact import contact_kernel, damping_ratio
from .geometry import chord_frames, geometric_offsets, transformation_matrix, transformations
from .kernels import (ResidualData, compact_element_data, contact_forces, element_pass, free_runs, lanes_data,
                      residual_kernel)
from .tangent import tangent_kernel
from .loads import G_ACC, added_mass_per_length, gravity_element_loads
from .section import area, polar_moment, poisson, second_moment, shear_coefficient

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Sections:
    """Element properties (all arrays (ne,), SI)."""

    E: np.ndarray
    G: np.ndarray
    A: np.ndarray
    I: np.ndarray
    J: np.ndarray
    kappa: np.ndarray
    m_axial: np.ndarray     # kg/m, steel (+ tool joints) + mud inside
    m_lateral: np.ndarray   # kg/m, m_axial + fluid added mass outside
    rho_I: np.ndarray       # kg·m, diametral rotary inertia per length
    rho_J: np.ndarray       # kg·m, polar inertia per length
    weight: np.ndarray      # N/m, buoyed weight per length
    od: np.ndarray
    id: np.ndarray
    eccentricity: np.ndarray

    @classmethod
    def from_pipe(cls, od, id_, E, G, rho, mud_density=0.0, added_mass_coefficient=0.0,
                  linear_mass=None, eccentricity=0.0, g=G_ACC, n=None):
        """Sections of steel tube; ``linear_mass`` (kg/m) overrides ρA (tool joints included).

        Buoyed weight m g (1 − ρ_mud/ρ); the mud inside moves with the string (mass ρ_f A_i),
        the mud outside adds C_a ρ_f π OD²/4 to lateral motion only.
        """
        arrs = np.broadcast_arrays(*(np.atleast_1d(np.asarray(x, float)) for x in
                                     (od, id_, E, G, rho, eccentricity)))
        if n is not None:
            arrs = [np.broadcast_to(a, (n,)).copy() for a in arrs]
        od, id_, E, G, rho, ecc = arrs
        A = area(od, id_)
        I = second_moment(od, id_)
        J = polar_moment(od, id_)
        kap = shear_coefficient(od, id_, poisson(E, G))
        m = rho * A if linear_mass is None else np.broadcast_to(np.asarray(linear_mass, float), od.shape).copy()
        inner = mud_density * np.pi * id_**2 / 4
        weight = m * g * (1.0 - mud_density / rho)
        m_ax = m + inner
        m_lat = m_ax + added_mass_per_length(od, mud_density, added_mass_coefficient)
        scale = m / (rho * A)   # tool joints raise rotary inertia in proportion to mass
        return cls(E, G, A, I, J, kap, m_ax, m_lat, rho * I * scale, rho * J * scale, weight, od, id_, ecc)


@dataclass(frozen=True)
class WallContact:
    """Contact parameters per node (arrays (nn,)): the wall a node can touch.

    clearance = (D_hole − D_contact)/2 (m), radius = D_contact/2 (m), stiffness (N/m per
    contact node), restitution e ∈ (0, 1], friction μ ≥ 0 (kinetic), active: where contact is
    checked. v_reg (m/s) regularizes the friction direction, delta_s (m, scalar or per node)
    smooths contact onset. static_ratio μ_s/μ ≥ 1 and stribeck_speed v_s (m/s) give the static
    coefficient and the Stribeck fall to μ (:mod:`.contact`); 1 is Coulomb friction. pull
    (bool, scalar or per node): the dashpot may pull while the node is in the wall (seed 002
    eq. 1 as written, with delta_s 0: the "seed002" law of :func:`.build.wall_contact_of`).
    """

    clearance: np.ndarray
    radius: np.ndarray
    stiffness: np.ndarray
    restitution: np.ndarray
    friction: np.ndarray
    active: np.ndarray | None = None
    v_reg: float = 1e-3
    delta_s: float | np.ndarray = 2e-5
    static_ratio: float = 1.0
    stribeck_speed: float = 0.1
    pull: bool | np.ndarray = False

    def __post_init__(self):
        if not (np.isfinite(self.v_reg) and self.v_reg > 0):
            raise CaseError("contact.v_reg", self.v_reg, "> 0 m/s (regularization speed of the friction direction)")
        if not (np.isfinite(self.static_ratio) and self.static_ratio >= 1.0):
            raise CaseError("friction_static_ratio", self.static_ratio, ">= 1 (static over kinetic friction)")
        if not (np.isfinite(self.stribeck_speed) and self.stribeck_speed > 0):
            raise CaseError("friction_stribeck_speed", self.stribeck_speed, "> 0 m/s")
        if np.any(~(np.asarray(self.delta_s, float) >= 0)):
            raise CaseError("contact.delta_s", self.delta_s, ">= 0 m (smoothing depth of the contact onset; 0: sharp)")
        k = np.asarray(self.stiffness, float)
        if np.any(~(k > 0)):
            raise CaseError("hole.contact_stiffness", float(k[~(k > 0)][0]), "> 0 N/m")
        e = np.asarray(self.restitution, float)
        if np.any(~((e > 0) & (e <= 1))):
            raise CaseError("hole.restitution", float(e[~((e > 0) & (e <= 1))][0]), "0 < e <= 1")
        c = np.asarray(self.clearance, float)
        if np.any(c < 0):
            raise CaseError("string.contact_od", float(c[c < 0][0]),
                            "a contact diameter not larger than the hole (clearance >= 0)")
        mu = np.asarray(self.friction, float)
        if np.any(mu < 0):
            raise CaseError("hole.friction", float(mu[mu < 0][0]), ">= 0")


@dataclass(frozen=True)
class Bend:
    """A bent housing: a stress-free kink of ``angle`` (rad) at the lower node of ``element``.

    The kink turns the string below it towards ``toolface`` (rad from the high side, towards
    the right side) plus the spin angle θx of that node, so the bend rotates with the string
    (seed 004: the housing's pre-stress, then rotary drilling). It enters as the element's
    stress-free end rotation d_free = γ (−sin φ, cos φ) on (θy, θz), φ = toolface + θx.
    """

    element: int
    angle: float
    toolface: float = 0.0


@dataclass(frozen=True)
class PointMass:
    """A rigid disk at a node: mass (kg), diametral and polar inertia (kg·m²)."""

    node: int
    mass: float
    Id: float = 0.0
    Ip: float = 0.0


def _rotate(T, Ke):
    """Tᵀ K T over elements."""
    return np.einsum("eji,ejk,ekl->eil", T, Ke, T, optimize=True)


def _sparse_pattern(*mats):
    """Row pointers (13,) and columns (k,) where any of the (ne,12,12) matrices is nonzero."""
    nz = np.zeros((12, 12), bool)
    for A in mats:
        nz |= np.any(A != 0.0, axis=0)
    rows, cols = np.nonzero(nz)    # row-major order
    rp = np.searchsorted(rows, np.arange(13)).astype(np.int64)
    return rp, cols.astype(np.int64)


def _blocks_of(T):
    """The four 3×3 diagonal blocks of block-diagonal T (ne,12,12), as (36, ne): (b, i, j) first."""
    B = np.stack([T[:, 3 * b:3 * b + 3, 3 * b:3 * b + 3] for b in range(4)], axis=1)
    return np.ascontiguousarray(B.reshape(-1, 36).T)


class FEModel:
    """Drill string (or any chain of beam elements) along a hole; see the module docstring."""

    def __init__(self, node_xyz, node_frames, sections: Sections, supports: Supports = Supports(),
                 contact: WallContact | None = None, point_masses=(), rayleigh=(0.0, 0.0),
                 fluid_density=0.0, drag_coefficient=0.0, lumped=False, geometric="state",
                 axial_force=None, extra_terms=(), elem_free=None, node_md=None, bends=()):
        self.node_xyz = np.asarray(node_xyz, float)
        self.node_frames = np.asarray(node_frames, float)
        nn = self.node_xyz.shape[0]
        self.n_nodes = nn
        self.n_elements = nn - 1
        self.node_md = (np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(self.node_xyz, axis=0), axis=1))])
                        if node_md is None else np.asarray(node_md, float))
        self.sec = sections
        self.supports = supports
        self.contact = contact
        self.extra_terms = tuple(extra_terms)
        if geometric not in ("state", "fixed", "none"):
            raise CaseError("model.geometric", geometric, "'state', 'fixed' or 'none'")
        self.geometric = geometric
        self.axial_force = None if axial_force is None else np.asarray(axial_force, float)
        if geometric == "fixed" and self.axial_force is None:
            raise CaseError("model.axial_force", None, "an array of element axial forces when geometric='fixed'")

        self.elem_frames, self.L = chord_frames(self.node_xyz, self.node_frames)
        Qa, Qb = transformations(self.node_frames, self.elem_frames)
        self.T = transformation_matrix(Qa, Qb)
        self.d_geom = geometric_offsets(Qa, Qb)
        self.d_free = np.zeros_like(self.d_geom) if elem_free is None else np.asarray(elem_free, float)
        self.bends = tuple(bends)
        for k, b in enumerate(self.bends):
            if not 0 <= b.element < self.n_elements:
                raise CaseError(f"bends[{k}].element", b.element, f"an element index 0–{self.n_elements - 1}")
            if not abs(b.angle) <= np.radians(10.0):
                raise CaseError(f"bends[{k}].angle", b.angle, "a bend of at most 10° (0.1745 rad)")
        s = sections
        phi = el.shear_parameter(self.L, s.E, s.G, s.A, s.I, s.kappa)
        K0e = el.stiffness(self.L, s.E, s.G, s.A, s.I, s.J, s.kappa)
        KGe = el.geometric_stiffness(self.L)
        Me = el.mass(self.L, s.m_axial, s.m_lateral, s.rho_I, s.rho_J, phi, lumped=lumped)
        Ge = el.gyroscopic(self.L, s.rho_J, phi)
        T = self.T
        self.K0n = _rotate(T, K0e)
        self.KGn = _rotate(T, KGe)
        self.Mn = _rotate(T, Me)
        self.Gn = _rotate(T, Ge)
        self._K0e, self._KGe = K0e, KGe
        dmis = self.d_geom - self.d_free
        self.f0 = np.einsum("eji,ej->ei", T, np.einsum("eij,ej->ei", K0e, dmis))
        self.axial_row = (s.E * s.A / self.L)[:, None] * (T[:, 6, :] - T[:, 0, :])
        # chord-frame data of the compiled kernels (module fem.kernels)
        self._Tb = _blocks_of(T)
        self._dmis = np.ascontiguousarray(dmis.T)
        self._EAL = np.ascontiguousarray(s.E * s.A / self.L)
        self._rp, self._col = _sparse_pattern(K0e, KGe, Me)
        r = np.repeat(np.arange(12), np.diff(self._rp))
        c = self._col
        self._ev = np.ascontiguousarray(np.stack([K0e[:, r, c].T, KGe[:, r, c].T, Me[:, r, c].T]))
        self._grp, self._gcol = _sparse_pattern(Ge)
        r = np.repeat(np.arange(12), np.diff(self._grp))
        self._gv = np.ascontiguousarray(Ge[:, r, self._gcol].T)
        # the same matrices in compact form for the dynamic residual (None if not of its structure)
        compact = compact_element_data(K0e, KGe, Me, Ge)
        self._compact = compact if compact is not None else (np.zeros((3, 10, 0)), np.zeros((2, 2, 3, 0)),
                                                             np.zeros((16, 0)))

        # node blocks: point masses (mass, rotary, gyroscopic) and grounded springs
        Mnode = np.zeros((nn, 6, 6))
        self.Gnode = np.zeros((nn, 6, 6))
        for pm in point_masses:
            Mnode[pm.node, [0, 1, 2], [0, 1, 2]] += pm.mass
            Mnode[pm.node, 3, 3] += pm.Ip
            Mnode[pm.node, [4, 5], [4, 5]] += pm.Id
            self.Gnode[pm.node, 4, 5] += pm.Ip
            self.Gnode[pm.node, 5, 4] -= pm.Ip
        Knode = np.zeros((nn, 6, 6))
        for dof, k in supports.springs.items():
            Knode[dof // NDOF, dof % NDOF, dof % NDOF] += k

        free = np.ones(nn * NDOF, bool)
        free[list(supports.fixed)] = False
        self.prescribed = tuple(supports.prescribed)
        for p in self.prescribed:
            free[p.dof] = False
        self.free = free
        self.asm = Assembler(nn, free)
        self.n = self.asm.n
        self.loads_full = np.zeros(nn * NDOF)
        for dof, f in supports.loads.items():
            self.loads_full[dof] += f
        fg = gravity_element_loads(self.elem_frames, self.L, s.weight)
        self.gravity_chord = fg
        self.gravity_full = self.asm.elem_vector(np.einsum("eji,ej->ei", T, fg))

        M_full = self.asm.full_matrix(self.Mn, Mnode)
        alpha, beta = rayleigh
        self._rayleigh = (float(alpha), float(beta))
        self._M_data = self.asm.data(self.Mn, Mnode)
        self._K0_data = self.asm.data(self.K0n, Knode)
        self._C0_data = alpha * self._M_data + beta * self._K0_data
        self._M = self.asm.csr(self._M_data)
        self._free_idx = np.nonzero(free)[0].astype(np.int64)
        self._pdof = np.array([p.dof for p in self.prescribed], dtype=np.int64)
        # M_fp a_p: the mass coupling of the prescribed DOFs, as dense columns over the free DOFs
        self._Mfp = np.ascontiguousarray(M_full[free][:, self._pdof].toarray().T)
        self._has_gyro_node = bool(np.any(self.Gnode))
        # point masses and springs, for the node pass of the kernels
        bn = np.nonzero(np.any(Mnode != 0.0, axis=(1, 2)) | np.any(self.Gnode != 0.0, axis=(1, 2)))[0]
        self._bnode = bn.astype(np.int64)
        self._bM = np.ascontiguousarray(Mnode[bn])
        self._bG = np.ascontiguousarray(self.Gnode[bn])
        self._sdof = np.array(list(supports.springs.keys()), dtype=np.int64)
        self._sk = np.array(list(supports.springs.values()), dtype=float)
        # node blocks of the reduced matrices (block tridiagonal): CSR slot of every block entry
        es = self.asm.elem_slots.reshape(-1, 12, 12)
        self._bt_D = np.concatenate([es[:, :6, :6], es[-1:, 6:, 6:]])
        self._bt_L = np.ascontiguousarray(es[:, 6:, :6])
        self._bt_U = np.ascontiguousarray(es[:, :6, 6:])
        fixed = np.nonzero(~free)[0]
        self._bt_pad = (fixed // 6) * 36 + (fixed % 6) * 7      # unit diagonal on non-free DOFs
        self._fr = free.astype(np.int8)     # free-DOF flags for the block tangent kernel
        self._S0 = None                     # (coefficients, D, L, U) of the constant iteration-matrix part

        # lumped lateral mass per node (for contact damping) and unbalance m·e per node
        m_node = np.zeros(nn)
        np.add.at(m_node, np.arange(nn - 1), s.m_lateral * self.L / 2)
        np.add.at(m_node, np.arange(1, nn), s.m_lateral * self.L / 2)
        m_node += Mnode[:, 1, 1]
        self.node_mass = m_node
        me = np.zeros(nn)
        np.add.at(me, np.arange(nn - 1), s.m_axial * self.L / 2 * s.eccentricity)
        np.add.at(me, np.arange(1, nn), s.m_axial * self.L / 2 * s.eccentricity)
        self.me = me
        self.beta = np.zeros(nn)
        self._has_unbalance = bool(np.any(me))
        # fluid drag coefficient ½ ρ C_d D L_trib per node
        od_node = np.zeros(nn)
        np.maximum.at(od_node, np.arange(nn - 1), s.od)
        np.maximum.at(od_node, np.arange(1, nn), s.od)
        ltrib = np.zeros(nn)
        np.add.at(ltrib, np.arange(nn - 1), self.L / 2)
        np.add.at(ltrib, np.arange(1, nn), self.L / 2)
        self.node_trib = ltrib
        self.drag = 0.5 * fluid_density * drag_coefficient * od_node * ltrib
        self._has_drag = bool(np.any(self.drag))
        if contact is not None:
            act = np.ones(nn, bool) if contact.active is None else np.asarray(contact.active, bool)
            self._cidx = np.nonzero(act)[0]
            c = contact
            self._c_args = [np.ascontiguousarray(np.asarray(a, float)[self._cidx]) for a in
                            (c.clearance, c.radius, c.stiffness)]
            zeta = damping_ratio(np.asarray(c.restitution, float)[self._cidx])
            cd = 2.0 * zeta * np.sqrt(self._c_args[2] * m_node[self._cidx])
            mu = np.ascontiguousarray(np.asarray(c.friction, float)[self._cidx])
            nc = self._cidx.size
            ds = np.ascontiguousarray(np.broadcast_to(np.asarray(c.delta_s, float), (nn,))[self._cidx])
            pull = np.ascontiguousarray(np.broadcast_to(np.asarray(c.pull, float), (nn,))[self._cidx])
            self._c_args += [cd, mu, np.full(nc, c.v_reg), ds, c.static_ratio * mu, np.full(nc, c.stribeck_speed), pull]
            self._cpar = np.ascontiguousarray(np.stack(self._c_args, axis=1))
        else:
            self._cidx = np.zeros(0, np.int64)
            self._cpar = np.zeros((0, 10))
        self._Pfix = np.ascontiguousarray(self.axial_force if geometric == "fixed" else np.zeros(nn - 1), dtype=float)
        self._geo = {"none": 0, "state": 1, "fixed": 2}[geometric]
        self._kernel_args = None
        self._last_contact = None
        log.debug("FE model: %d nodes, %d unknowns, %d nonzeros", nn, self.n, self.asm.nnz)

    def set_loads(self, loads: dict[int, float]) -> None:
        """Replace the nodal loads (full DOF → N or N·m), e.g. another WOB for the next load case."""
        self.loads_full[:] = 0.0        # in place: the compiled kernels hold this array
        for dof, f in loads.items():
            self.loads_full[dof] += f

    # ---- state handling -------------------------------------------------------------------
    def expand(self, q, t=0.0, v=None, a=None):
        """Full q, v, a from the free DOFs (v, a: zero where not given) and the prescribed motions at t."""
        nf = self.n_nodes * NDOF
        qf = np.zeros(nf)
        idx = self._free_idx
        qf[idx] = q
        vf = np.zeros(nf)
        af = np.zeros(nf)
        if v is not None:
            vf[idx] = v
        if a is not None:
            af[idx] = a
        for p in self.prescribed:
            qf[p.dof], vf[p.dof], af[p.dof] = p.motion(t)
        return qf, vf, af

    def mass(self) -> sp.csr_matrix:
        return self._M

    def axial_forces(self, q_full):
        """Element axial force P (N, tension > 0) from the state."""
        return np.einsum("ej,ej->e", self.axial_row, self.asm.gather(q_full))

    # ---- pieces ---------------------------------------------------------------------------
    def internal_force(self, q_full, scale=1.0):
        """f_int (full) = Σ Tᵀ(K₀ + P K_G)(Tq + scale·(d_geom − d_free)) and P (ne,) or None."""
        f = np.zeros(self.n_nodes * NDOF)
        P = np.empty(self.n_elements)
        element_pass(q_full, q_full, np.zeros(0), False, float(scale), self._geo, self._Pfix, self._Tb,
                     self._dmis, self._EAL, self._rp, self._col, self._ev, self._grp, self._gcol, self._gv, 0.0, 0.0,
                     f, f, P)
        P = None if self.geometric == "none" else P
        self._add_bend_forces(f, q_full, P, scale)
        for dof, k in self.supports.springs.items():
            f[dof] += k * q_full[dof]
        return f, P, self.asm.gather(q_full)

    def set_toolface(self, toolface: float) -> None:
        """Turn every bent housing to ``toolface`` (rad from the high side towards the right side),
        e.g. the next toolface of a static sweep over one revolution (the bends are not in f0)."""
        self.bends = tuple(Bend(b.element, b.angle, float(toolface)) for b in self.bends)

    def _add_bend_forces(self, f, q_full, P, scale):
        for b, (fb, _) in zip(self.bends, self._bend_terms(q_full, P, scale)):
            f[6 * b.element:6 * b.element + 12] += fb

    def _bend_dfree(self, b: Bend, q_full):
        """d_free (12,) of a rotating bend and its derivative with respect to the node's θx."""
        phi = b.toolface + q_full[6 * (b.element + 1) + 3]
        df = np.zeros(12)
        dd = np.zeros(12)
        df[10], df[11] = -b.angle * np.sin(phi), b.angle * np.cos(phi)
        dd[10], dd[11] = -b.angle * np.cos(phi), -b.angle * np.sin(phi)
        return df, dd

    def _bend_terms(self, q_full, P, scale):
        """Per bend: node-frame force −scale·Tᵀ(K₀ + P K_G) d_free (12,) and its element tangent (12,12)."""
        out = []
        for b in self.bends:
            e = b.element
            df, dd = self._bend_dfree(b, q_full)
            Ke = self._K0e[e] + (0.0 if P is None else P[e]) * self._KGe[e]
            f = -scale * self.T[e].T @ (Ke @ df)
            Kt = np.zeros((12, 12))
            Kt[:, 9] = -scale * self.T[e].T @ (Ke @ dd)
            if P is not None and self.geometric == "state":
                Kt += np.outer(-scale * self.T[e].T @ (self._KGe[e] @ df), self.axial_row[e])
            out.append((f, Kt))
        return out

    def _add_bend_tangent(self, kd, q_full, P, scale=1.0):
        es = self.asm.elem_slots
        for b, (_, Kt) in zip(self.bends, self._bend_terms(q_full, P, scale)):
            np.add.at(kd, es[b.element * 144:(b.element + 1) * 144], Kt.ravel())

    @property
    def contact_nodes(self) -> np.ndarray:
        """Indices of the nodes checked for wall contact."""
        return self._cidx if self.contact is not None else np.zeros(0, int)

    @property
    def contact_clearance(self) -> np.ndarray:
        """Radial clearance (m) at :attr:`contact_nodes`."""
        return self._c_args[0] if self.contact is not None else np.zeros(0)

    @property
    def contact_stiffness(self) -> np.ndarray:
        """Wall stiffness (N/m) at :attr:`contact_nodes`."""
        return self._c_args[2] if self.contact is not None else np.zeros(0)

    def _contact_raw(self, q_full, v_full, friction=True):
        """Contact kernel at the contact nodes: f (nc,4), dfdq, dfdv (nc,4,4), F_n (nc,)."""
        idx = self._cidx
        x = np.ascontiguousarray(q_full.reshape(-1, 6)[idx, :4])
        xd = np.ascontiguousarray(v_full.reshape(-1, 6)[idx, :4])
        z = np.zeros(idx.size)
        a = self._c_args
        args = a if friction else a[:4] + [z] + a[5:7] + [z] + a[8:]    # μ and μ_s off
        return contact_kernel(x, xd, *args)

    def contact_force(self, q_full, v_full, friction=True):
        """Wall contact on the string: full f and node blocks dfdq, dfdv (nn,6,6), F_n per contact node.

        ``friction=False`` gives the normal force alone (the frictionless contact springs of a
        linearization).
        """
        nf = self.n_nodes * NDOF
        f = np.zeros(nf)
        if self.contact is None:
            return f, None, None, np.zeros(0)
        idx = self._cidx
        fc, Jq, Jv, Fn = self._contact_raw(q_full, v_full, friction)
        f.reshape(-1, 6)[idx, :4] = fc
        Bq = np.zeros((self.n_nodes, 6, 6))
        Bv = np.zeros((self.n_nodes, 6, 6))
        Bq[idx, :4, :4] = Jq
        Bv[idx, :4, :4] = Jv
        return f, Bq, Bv, Fn

    def contact_normal(self, q_full, v_full=None):
        """Normal contact force (N) at every node (zero where not in contact)."""
        out = np.zeros(self.n_nodes)
        if self.contact is None:
            return out
        v_full = np.zeros_like(q_full) if v_full is None else v_full
        _, _, _, Fn = self.contact_force(q_full, v_full)
        out[self._cidx] = Fn
        return out

    def contact_node_forces(self, q_full, v_full, copy=True):
        """Wall contact at :attr:`contact_nodes` without Jacobians: f (nc,4) on (u, v, w, θx), F_n (nc,).

        At the state of the last residual (a converged step's, for the run's observer) the
        forces that residual computed are returned (``copy=False``: the model's own arrays, to
        be read before the next residual).
        """
        last = self._last_contact
        if last is not None and ((last[0] is q_full and last[1] is v_full)
                                 or (np.array_equal(last[0], q_full) and np.array_equal(last[1], v_full))):
            return (last[2].copy(), last[3].copy()) if copy else (last[2], last[3])
        return contact_forces(q_full, v_full, self._cidx, self._cpar)

    # ---- the integrator interface ---------------------------------------------------------
    def prescribed_at(self, t):
        """(pq, pv, pa) (n_p,): value, rate and acceleration of the prescribed DOFs at time t."""
        n_p = len(self.prescribed)
        pq, pv, pa = np.empty(n_p), np.empty(n_p), np.empty(n_p)
        for i, p in enumerate(self.prescribed):
            pq[i], pv[i], pa[i] = p.motion(t)
        return pq, pv, pa

    @property
    def kernel_args(self) -> ResidualData:
        """The model's arrays of :func:`~.kernels.residual_kernel` (after q, v, a, free, pdof, pq,
        pv, pa) as one record: for compiled callers that fuse the residual with their own work
        (``drillstring.transient.fused``). Bends and extra terms are not in it."""
        args = self._kernel_args
        if args is None:
            plane = self._compact[0]
            lanes = (np.zeros(0) if plane.shape[2] == 0 else     # not of the compact structure
                     lanes_data(self._Tb, self._dmis, self._EAL, self._Pfix, *self._compact))
            args = self._kernel_args = ResidualData(
                self._Mfp, self.gravity_full, self.loads_full, self._Pfix, self._geo, float(self._rayleigh[0]),
                float(self._rayleigh[1]), self._Tb, self._dmis, self._EAL, self._rp, self._col, self._ev,
                self._grp, self._gcol, self._gv, self._cidx, self._cpar,
                self.me if self._has_unbalance else np.zeros(0), self.beta,
                self.drag if self._has_drag else np.zeros(0), self._sdof, self._sk, self._bnode, self._bM, self._bG,
                lanes, free_runs(self._free_idx))
        return args

    def note_contact(self, qf, vf, fc, Fn):
        """Remember the contact forces a residual computed at (qf, vf) (see contact_node_forces)."""
        self._last_contact = (qf, vf, fc, Fn)

    def _evaluate(self, t, q, v, a):
        """One compiled pass: reduced r and M a (a may be empty), full q and v."""
        pq, pv, pa = self.prescribed_at(t)
        r, ma, qf, vf, P, fc, Fn = residual_kernel(q, v, a, self._free_idx, self._pdof, pq, pv, pa,
                                                   self.kernel_args)
        self._last_contact = (qf, vf, fc, Fn)
        if self.bends:
            fb = np.zeros(qf.size)
            self._add_bend_forces(fb, qf, None if self.geometric == "none" else P, 1.0)
            r += fb[self._free_idx]
        red = self.asm.reduced_index
        for term in self.extra_terms:
            entries = getattr(term, "force_entries", None)
            if entries is not None:      # a few DOFs: no full-size vector per residual
                dofs, vals = entries(t, qf, vf)
                if len(dofs) > 8:        # many (a moving wall, sea loads on a riser): one scatter
                    k = red[np.asarray(dofs)]
                    ok = k >= 0
                    np.subtract.at(r, k[ok], np.asarray(vals, float)[ok])
                    continue
                for dof, val in zip(dofs, vals):
                    k = red[dof]
                    if k >= 0:
                        r[k] -= val
            else:
                fx, _, _ = term.evaluate(t, qf, vf)
                r -= fx[self._free_idx]
        return r, ma

    def residual(self, t, q, v):
        """r(t, q, v) (n,) with M a + r = 0 the equations of motion of the free DOFs."""
        return self._evaluate(t, np.asarray(q, float), np.asarray(v, float), np.zeros(0))[0]

    def residual_inertia(self, t, q, v, a):
        """(r(t, q, v), M a), both (n,), from one pass over the elements."""
        return self._evaluate(t, np.asarray(q, float), np.asarray(v, float), np.asarray(a, float))

    def _tangent_args(self, qf, vf, dyn, scale):
        return (qf, vf, dyn, float(scale), self._geo, self._Pfix, self._Tb, self._dmis, self._EAL,
                self._rp, self._col, self._ev, self._grp, self._gcol, self._gv, self.KGn, self.Gn,
                self.axial_row, self.asm.elem_slots, self.asm.node_slots)

    def _tangent_node_args(self, dyn):
        return (self._cidx, self._cpar, self.me if (dyn and self._has_unbalance) else np.zeros(0), self.beta,
                self.drag if (dyn and self._has_drag) else np.zeros(0), self._bnode, self._bG)

    def _tangent_data(self, qf, vf, dyn, scale):
        """CSR data (nnz+1, last = trash) of K (and C with dyn) at full qf, vf, bends included."""
        nnz = self.asm.nnz
        kd = np.zeros(nnz + 1)
        kd[:nnz] = self._K0_data
        cd = np.zeros(nnz + 1)
        if dyn:
            cd[:nnz] = self._C0_data
        none = np.zeros((0, 6, 6))
        P = tangent_kernel(*self._tangent_args(qf, vf, dyn, scale), kd, cd, *self._tangent_node_args(dyn),
                           False, self._fr, none, none, none, 0.0, 0.0)
        if self.bends:
            self._add_bend_tangent(kd, qf, None if self.geometric == "none" else P, scale)
        return kd, cd

    def _constant_blocks(self, cM, cC, cK):
        """Node blocks (D, L, U) of cM M + cC C₀ + cK K₀ with a unit diagonal on fixed DOFs,
        kept for the last coefficients (they change only with the step size)."""
        key = (cM, cC, cK)
        if self._S0 is None or self._S0[0] != key:
            nnz = self.asm.nnz
            S = np.zeros(nnz + 1)
            S[:nnz] = cM * self._M_data + cC * self._C0_data + cK * self._K0_data
            D, L, U = S[self._bt_D], S[self._bt_L], S[self._bt_U]
            D.reshape(-1)[self._bt_pad] = 1.0
            self._S0 = (key, D, L, U)
        return self._S0[1:]

    def _extra_jacobians(self, t, qf, vf):
        """(K_x, C_x) of each extra term, sparse full-size or None."""
        return [term.evaluate(t, qf, vf)[1:] for term in self.extra_terms]

    def tangent(self, t, q, v):
        """(K, C) = (∂r/∂q, ∂r/∂v) as reduced CSR matrices (compiled scatter, no temporaries)."""
        qf, vf, _ = self.expand(q, t, v)
        nnz = self.asm.nnz
        kd, cd = self._tangent_data(qf, vf, True, 1.0)
        K = self.asm.csr(kd[:nnz])
        C = self.asm.csr(cd[:nnz])
        f = self.free
        for Kx, Cx in self._extra_jacobians(t, qf, vf):
            if Kx is not None:
                K = K - Kx.tocsr()[f][:, f]
            if Cx is not None:
                C = C - Cx.tocsr()[f][:, f]
        return K, C

    def iteration_matrix(self, t, q, v, cM, cC, cK):
        """cM M + cC C + cK K as node blocks (:class:`BlockTridiagonal`, a chain of elements).

        Falls back to a sparse matrix when an extra term couples nodes that are not neighbours.
        """
        qf, vf, _ = self.expand(q, t, v)
        nnz = self.asm.nnz
        if self.bends:    # the bend's tangent is written as CSR data
            kd, cd = self._tangent_data(qf, vf, True, 1.0)
            S = np.empty(nnz + 1)
            S[:nnz] = cM * self._M_data + cC * cd[:nnz] + cK * kd[:nnz]
            S[nnz] = 0.0
            D, L, U = S[self._bt_D], S[self._bt_L], S[self._bt_U]
            D.reshape(-1)[self._bt_pad] = 1.0
        else:             # straight into the node blocks: no CSR data, no gathers
            D, L, U = (B.copy() for B in self._constant_blocks(cM, cC, cK))
            none = np.zeros(0)
            tangent_kernel(*self._tangent_args(qf, vf, True, 1.0), none, none, *self._tangent_node_args(True),
                           True, self._fr, D, L, U, float(cK), float(cC))
        rows, cols, vals = [], [], []     # the extra terms' entries on free DOFs (full numbering)
        for Kx, Cx in self._extra_jacobians(t, qf, vf):
            for c, X in ((cK, Kx), (cC, Cx)):
                if X is None or c == 0.0:
                    continue
                if hasattr(X, "rows"):      # a few entries (bitrock.LazySparse): no scipy round trip
                    r_, c_, v_ = (np.asarray(X.rows, np.int64), np.asarray(X.cols, np.int64),
                                  np.asarray(X.vals, float))
                else:
                    X = X.tocsr().tocoo()
                    r_, c_, v_ = X.row, X.col, X.data
                ok = self.free[r_] & self.free[c_]
                rows.append(r_[ok])
                cols.append(c_[ok])
                vals.append(-c * v_[ok])
        if rows:
            i, j, val = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
            ni, nj = i // 6, j // 6
            if np.any(np.abs(ni - nj) > 1):    # couples nodes that are not neighbours: sparse
                red = self.asm.reduced_index
                return BlockTridiagonal(D, L, U, self._free_idx).tocsc() + sp.csr_matrix(
                    (val, (red[i], red[j])), shape=(self.n, self.n))
            for B, sel, nb in ((D, ni == nj, ni), (U, nj == ni + 1, ni), (L, ni == nj + 1, nj)):
                np.add.at(B, (nb[sel], i[sel] % 6, j[sel] % 6), val[sel])
        return BlockTridiagonal(D, L, U, self._free_idx)

    # ---- statics ---------------------------------------------------------------------------
    def static_residual(self, q, v_kin, lam=1.0):
        """Static residual with the friction direction from an imposed kinematic velocity.

        r = f_int(q; λ·prebend) − λ(f_gravity + f_loads) − f_contact(q, v_kin) (n,). v_kin (full)
        holds the tripping speed on u and the rotation speed on θx; damping, gyroscopic and
        drag forces are absent in equilibrium.
        """
        qf, _, _ = self.expand(q, 0.0)
        fint, _, _ = self.internal_force(qf, scale=lam)
        r = fint - lam * (self.gravity_full + self.loads_full) - self.contact_force(qf, v_kin)[0]
        return r[self.free]

    def static_tangent(self, q, v_kin, lam=1.0):
        """∂(static residual)/∂q (reduced CSR)."""
        qf, _, _ = self.expand(q, 0.0)
        kd, _ = self._tangent_data(qf, np.asarray(v_kin, float), False, lam)
        return self.asm.csr(kd[:self.asm.nnz])

    def gyroscopic_matrix(self) -> sp.csr_matrix:
        """G per rad/s of uniform spin (elements and disks), for modal / Campbell analyses."""
        return self.asm.matrix(self.Gn, self.Gnode if self._has_gyro_node else None)

    def linear_stiffness(self, axial_force=None, contact_blocks=None) -> sp.csr_matrix:
        """K₀ + Σ P K_G (+ contact springs), for modal analyses about a given state."""
        kb = None if axial_force is None else np.asarray(axial_force)[:, None, None] * self.KGn
        return self.asm.csr(self._K0_data + self.asm.data(kb, contact_blocks))

    # ---- post-processing -----------------------------------------------------------------
    def element_deformation(self, q_full, scale=1.0):
        """Chord-frame element displacements d = Tq + scale·(d_geom − d_free) (ne,12)."""
        return self._deformation(q_full, scale, None)[0]

    def _deformation(self, q_full, scale, elements):
        """d and the node-frame DOFs qe of all elements (None) or of the listed ones."""
        e = slice(None) if elements is None else elements
        qe = self.asm.gather(q_full) if elements is None else q_full[self.asm.elem_dofs[e]]
        d = np.einsum("eij,ej->ei", self.T[e], qe) + scale * (self.d_geom[e] - self.d_free[e])
        ids = np.arange(self.n_elements) if elements is None else elements
        for b in self.bends:
            d[ids == b.element] -= scale * self._bend_dfree(b, q_full)[0]
        return d, qe

    def end_force_operator(self, elements):
        """(dofs (k,12), T (k,12,12), K₀ (k,12,12), offset (k,12), f_eq (k,12)) of the listed elements,
        so that their :meth:`element_end_forces` are K₀ (T q[dofs] + offset) − f_eq at scale 1,
        without geometric terms: the data a compiled per-step sampler needs. None when one of
        them holds a bent housing (its offset turns with the spin; use element_end_forces)."""
        elements = np.asarray(elements, dtype=np.int64)
        if any(b.element in set(elements.tolist()) for b in self.bends):
            return None
        c = np.ascontiguousarray
        return (c(self.asm.elem_dofs[elements]).astype(np.int64), c(self.T[elements]), c(self._K0e[elements]),
                c(self.d_geom[elements] - self.d_free[elements]), c(self.gravity_chord[elements]))

    def element_end_forces(self, q_full, scale=1.0, geometric=False, elements=None):
        """Chord-frame element nodal forces s = K₀ d (ne,12), d = Tq + scale·(d_geom − d_free).

        K₀ d − f_eq is the constitutive part: its ends give the section's axial force, torque and
        bending moments (M = EI × bending of the element), once the fixed-end forces f_eq of the
        element's own weight (scaled like the loads) are taken off. ``geometric`` adds P K_G d,
        the transverse force that the axial load exerts through the element's rotation, which
        belongs to the nodal force balance, not to the section moment. ``elements`` (an index
        array) gives the rows of those elements only (monitors: a few of many elements).
        """
        elements = None if elements is None else np.asarray(elements, dtype=np.int64)
        e = slice(None) if elements is None else elements
        d, qe = self._deformation(q_full, scale, elements)
        s = np.einsum("eij,ej->ei", self._K0e[e], d) - scale * self.gravity_chord[e]
        if geometric and self.geometric != "none":
            P = (np.einsum("ej,ej->e", self.axial_row[e], qe) if self.geometric == "state"
                 else self.axial_force[e])
            s += P[:, None] * np.einsum("eij,ej->ei", self._KGe[e], d)
        return s
