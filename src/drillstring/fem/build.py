"""From a :class:`~drillstring.case.Case` to the FE model (mesh → sections, contact, end conditions).

Sections come from the string's properties per element (tool joints in the linear mass),
contact per node from the hole (diameter, friction, wall stiffness, restitution) and the
string's contact diameter at the node (pipe body, tool joint or stabilizer blade, as the mesh
reports it). A bent housing becomes a :class:`~drillstring.fem.model.Bend`: the stress-free kink
of the element just above the bend node, turned to the toolface (0 = towards the high side)
plus the node's spin angle.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from ..errors import CaseError
from ..mesh import build_mesh
from ..operations import gravity, rotating_case
from .boundary import TX, U, EndConditions, drilling_supports
from .model import Bend, FEModel, Sections, WallContact

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class FEOptions:
    """Model choices that are not in the case file."""

    element_length: float | None = None   # override the case's default element length (m)
    geometric: str = "state"
    lumped: bool = False
    rayleigh: tuple[float, float] = (0.0, 0.0)
    v_reg: float = 1e-3                   # m/s, friction regularization
    # m, contact-onset smoothing depth: 0.3 mm makes Newton's contact switching smooth enough
    # (Jinqian back-reaming: 481 → 82 iterations) and moves hook loads by < 0.1 % against
    # 0.02 mm; capped at a tenth of the node's clearance (stabilizers, gauge bits)
    delta_s: float = 3e-4
    toolface: float = 0.0                 # rad, bend direction from the high side
    bit_tilt: str = "free"


def check_mesh(case, mesh) -> None:
    """Every stabilizer has a node on its blades, every motor bend a node at the bend."""
    ds = case.drillstring()
    for k, p in enumerate(ds.components):
        if p.kind == "stabilizer":
            lo, hi = p.md_top, p.md_bottom
            bl = getattr(p, "blade_length", None)
            if bl is not None and bl < p.length:
                mid = 0.5 * (lo + hi)
                lo, hi = mid - bl / 2, mid + bl / 2
            if not np.any((mesh.node_md >= lo - 1e-6) & (mesh.node_md <= hi + 1e-6)):
                raise CaseError(f"string.component[{k}]", p.name or p.kind,
                                f"a mesh node on the stabilizer blades ({lo:.2f}–{hi:.2f} m MD); refine the mesh")
        if p.kind == "motor" and getattr(p, "bend_angle", 0.0) and getattr(p, "bend_position", None) is not None:
            md_b = p.md_bottom - p.bend_position
            if np.min(np.abs(mesh.node_md - md_b)) > 1e-6:
                raise CaseError(f"string.component[{k}].bend_position", p.bend_position,
                                f"a mesh node at the bend (MD {md_b:.2f} m)")
        elif getattr(p, "bend_angle", 0.0) and p.kind != "motor":
            raise CaseError(f"string.component[{k}].bend_angle", p.bend_angle, "a bend only on a motor")


def bends_of(case, mesh, toolface=0.0) -> list[Bend]:
    """The bent housings of the string as :class:`Bend` s on the element just above each bend node.

    The element above the bend, straight in its stress-free state, meets the lower part of the
    motor at the bend angle γ: its lower end is stress-free when turned by γ towards the
    toolface relative to the lower part, i.e. d_free's end rotation is the rotation carrying
    the upper axis into the lower one, about the axis t × (toolface direction); it turns with
    the spin angle of the bend node.
    """
    out = []
    ds = case.drillstring()
    for p in ds.components:
        g = getattr(p, "bend_angle", 0.0)
        if p.kind != "motor" or not g or getattr(p, "bend_position", None) is None:
            continue
        node = int(np.argmin(np.abs(mesh.node_md - (p.md_bottom - p.bend_position))))
        if node >= 1:
            # the upper element's lower end carries the lower part's section, turned by γ
            # towards n = cos(tf) h + sin(tf) r: the rotation γ (t × n) (see Bend)
            out.append(Bend(node - 1, g, toolface))
    return out


def sections_of(case, mesh, eccentricity: float | None = None) -> Sections:
    """Element sections from the string's properties (tool joints in the linear mass, mud
    inside and added mass outside); ``eccentricity`` (m) overrides the components' own."""
    e = mesh.elem
    ecc = e.eccentricity if eccentricity is None else np.full(mesh.n_elements, float(eccentricity))
    return Sections.from_pipe(e.od, e.id, e.E, e.G, e.rho, case.mud.density, case.mud.added_mass_coefficient,
                              linear_mass=e.linear_mass, eccentricity=ecc, g=gravity(case))


def wall_contact_of(mesh, v_reg: float = 1e-3, delta_s: float | None = 3e-4, static_ratio: float = 1.0,
                    stribeck_speed: float = 0.1, laws=None) -> WallContact:
    """Wall contact at every node but the top and the bit (held on the hole axis).

    ``delta_s`` (m): contact-onset smoothing, capped at a tenth of each node's clearance;
    None for the contact law's own (sharp) default. ``static_ratio`` μ_s/μ and
    ``stribeck_speed`` (m/s): the static coefficient and the Stribeck fall to the hole's μ.
    ``laws``: the ``contact_law`` of each hole section (``[h.contact_law for h in
    case.hole_sections]``); where it is "seed002" the law is seed 002's eq. 1 as written
    (sharp onset, the dashpot may pull: ``delta_s`` 0, ``pull``).
    """
    h = mesh.node_hole
    clearance = (h.diameter - mesh.node_contact_od) / 2.0
    active = np.ones(mesh.n_nodes, bool)
    active[[0, -1]] = False        # the top and the bit are held on the hole axis
    clearance = np.where(active, clearance, np.maximum(clearance, 0.0))
    if np.any(clearance < 0):
        i = int(np.nonzero(clearance < 0)[0][0])
        raise CaseError("string.contact_od", float(mesh.node_contact_od[i]),
                        f"not larger than the hole ({h.diameter[i]:.4f} m at MD {mesh.node_md[i]:.1f} m)")
    smooth = {} if delta_s is None else {"delta_s": np.minimum(delta_s, np.maximum(0.1 * clearance, 1e-6))}
    if laws is not None and "seed002" in laws:
        paper = np.array([laws[j] == "seed002" for j in h.section])
        ds = np.broadcast_to(np.asarray(smooth.get("delta_s", WallContact.delta_s), float), paper.shape)
        smooth = {"delta_s": np.where(paper, 0.0, ds), "pull": paper}
    return WallContact(clearance, mesh.node_contact_od / 2.0, h.contact_stiffness, h.restitution,
                       h.friction, active=active, v_reg=v_reg, static_ratio=static_ratio,
                       stribeck_speed=stribeck_speed, **smooth)


def fe_model(case, mesh=None, ec: EndConditions | None = None, options: FEOptions = FEOptions()):
    """The :class:`FEModel` of a case, and its mesh and end conditions."""
    mesh = build_mesh(case, element_length=options.element_length) if mesh is None else mesh
    check_mesh(case, mesh)
    sec = sections_of(case, mesh)
    contact = wall_contact_of(mesh, options.v_reg, options.delta_s,
                              laws=[h.contact_law for h in case.hole_sections])
    if ec is None:     # the case's rotating state (drillstring.operations), as every model reads it
        lc = rotating_case(case)
        ec = EndConditions(bit_axial="force" if lc.wob > 0 else "free", wob=lc.wob,
                           torque_on_bit=lc.tob, bit_tilt=options.bit_tilt)
    sup = drilling_supports(mesh.n_nodes, ec)
    model = FEModel(mesh.node_xyz, mesh.node_frames, sec, sup, contact=contact, rayleigh=options.rayleigh,
                    fluid_density=case.mud.density, drag_coefficient=case.mud.drag_coefficient,
                    lumped=options.lumped, geometric=options.geometric, node_md=mesh.node_md,
                    bends=bends_of(case, mesh, options.toolface))
    model.bit_nodes = bit_nodes_of(case, mesh)
    return model, mesh, ec


def bit_nodes_of(case, mesh) -> np.ndarray:
    """Nodes on the bit (its face, the last node, first): where the formation and the hole
    touch the bit, the face held on the hole axis, the gauge through wall contact."""
    ds = case.drillstring()
    bit = ds.components[0]
    if bit.kind != "bit":
        return np.array([mesh.n_nodes - 1])
    on = np.nonzero(mesh.node_md >= bit.md_top - 1e-6)[0]
    return np.concatenate([[mesh.n_nodes - 1], on[on != mesh.n_nodes - 1]])


def bit_loads(model: FEModel, wob: float, tob: float) -> dict[int, float]:
    """Nodal loads of a WOB (compressive, N) and a torque on bit resisting rotation (N·m)."""
    bit = 6 * (model.n_nodes - 1)
    out = {}
    if wob:
        out[bit + U] = -wob
    if tob:
        out[bit + TX] = -tob
    return out
