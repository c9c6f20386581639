"""Finite-element mesh of the string along the hole.

Nodes lie on the hole axis at measured depths ``node_md`` from the string's top to the bit.
Every component boundary, every stabilizer (blade ends and centre), a motor's bend and every
hole-section boundary within the string is a node; between them elements are of equal length,
no longer than the target length of the zone they are in: the case's ``[[mesh.zone]]`` lengths
(seed 000: 8.5 m in the vertical section, 6 m in the deflecting and horizontal sections), the
default ``mesh.element_length`` elsewhere, and ``mesh.bha_element_length`` in the BHA (the
components below the lowest heavy-weight or drill pipe).

Each element lies within one component, so it carries that component's section properties,
and it is a straight chord between its nodes with its own frame (rows: chord tangent, the
high side projected normal to the chord, their cross product).
"""
from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from ..errors import CaseError
from ..string.drillstring import DrillString, StringProps
from ..well.hole import Hole, HoleProps
from ..well.trajectory import Trajectory, WellPoints

log = logging.getLogger(__name__)

__all__ = ["Mesh", "build_mesh", "mesh_nodes"]

_MERGE = 1e-3  # m: mandatory nodes closer than this are merged (no sliver elements)


@dataclass(frozen=True)
class Mesh:
    """Nodes and elements of the string (SI). ``n`` nodes, ``n - 1`` elements, top to bit.

    Attributes
    ----------
    node_md, node_xyz, node_frames:
        MD (n,), position (n, 3) [N, E, TVD] and local frame (n, 3, 3) with rows t, h, r.
    node_hole:
        Hole properties at the nodes.
    node_contact_od:
        Contact diameter at each node (largest of the adjacent elements'), m.
    elem_length, elem_frames:
        Chord length (n−1,) and chord frame (n−1, 3, 3), rows e1 (chord), e2, e3.
    elem_arc_length:
        Length of the hole axis between the nodes (≥ chord length), m.
    elem:
        Section properties per element (:class:`StringProps`).
    elem_in_bha:
        True for elements in the BHA.
    stabilizer_nodes:
        Indices of the nodes at stabilizer blade centres.
    """

    node_md: np.ndarray
    node_xyz: np.ndarray
    node_frames: np.ndarray
    node_hole: HoleProps
    node_contact_od: np.ndarray
    node_points: WellPoints
    elem_length: np.ndarray
    elem_arc_length: np.ndarray
    elem_frames: np.ndarray
    elem: StringProps
    elem_in_bha: np.ndarray
    stabilizer_nodes: np.ndarray

    @property
    def n_nodes(self) -> int:
        return int(self.node_md.size)

    @property
    def n_elements(self) -> int:
        return int(self.elem_length.size)

    @property
    def n_dof(self) -> int:
        return 6 * self.n_nodes

    def node_at(self, md: float) -> int:
        """Index of the node nearest to ``md``."""
        if not self.node_md[0] - 1e-9 <= md <= self.node_md[-1] + 1e-9:
            raise CaseError("md", md, f"outside the string {self.node_md[0]:g}–{self.node_md[-1]:g} m")
        return int(np.argmin(np.abs(self.node_md - md)))

    def summary(self) -> dict:
        return {
            "nodes": self.n_nodes, "elements": self.n_elements, "dof": self.n_dof,
            "min_element_m": float(self.elem_length.min()), "max_element_m": float(self.elem_length.max()),
            "bha_elements": int(self.elem_in_bha.sum()),
        }


def _bha_top(ds: DrillString) -> float:
    """MD of the top of the BHA: the bottom of the lowest heavy-weight or drill pipe."""
    for p in ds.components:  # bit first
        if p.kind in ("heavy_weight", "drill_pipe"):
            return p.md_bottom
    return ds.top_md


def _target_length(md_mid: np.ndarray, zones, default: float, bha_len: float, bha_top: float) -> np.ndarray:
    out = np.full(md_mid.shape, default)
    for z in zones:
        inside = (md_mid >= z.md_top) & (md_mid < z.md_bottom)
        out[inside] = z.element_length
    out[md_mid > bha_top] = np.minimum(out[md_mid > bha_top], bha_len)
    return out


def mesh_nodes(ds: DrillString, hole: Hole, zones=(), element_length: float = 6.0,
               bha_element_length: float = 1.0) -> np.ndarray:
    """Node MDs (top to bit) honouring every mandatory point and the target lengths."""
    mandatory = list(ds.boundaries)
    mandatory += list(ds.stabilizer_centres())
    hb = hole.boundaries()
    mandatory += [b for b in hb if ds.top_md < b < ds.bit_md]
    mandatory += [z.md_top for z in zones if ds.top_md < z.md_top < ds.bit_md]
    mandatory += [z.md_bottom for z in zones if ds.top_md < z.md_bottom < ds.bit_md]
    pts = np.unique(np.asarray(mandatory, dtype=float))
    pts = pts[(pts >= ds.top_md - 1e-9) & (pts <= ds.bit_md + 1e-9)]
    keep = np.concatenate([[True], np.diff(pts) > _MERGE])
    pts = pts[keep]
    pts[-1] = ds.bit_md
    gaps = np.diff(pts)
    target = _target_length(0.5 * (pts[:-1] + pts[1:]), zones, element_length, bha_element_length, _bha_top(ds))
    counts = np.maximum(1, np.ceil(gaps / target - 1e-9).astype(int))
    nodes = [pts[:1]]
    for a, g, n in zip(pts[:-1], gaps, counts):
        nodes.append(a + g * np.arange(1, n + 1) / n)
    return np.concatenate(nodes)


def build_mesh(case, *, element_length: float | None = None) -> Mesh:
    """Mesh the case's string in its well (see the module docstring)."""
    traj: Trajectory = case.trajectory()
    hole: Hole = case.hole()
    ds: DrillString = case.drillstring()
    spec = case.mesh
    md = mesh_nodes(ds, hole, spec.zone, element_length or spec.element_length, spec.bha_element_length)
    pts = traj.at(md, field="mesh")
    mid = 0.5 * (md[:-1] + md[1:])
    elem = ds.at(mid)
    chord = pts.xyz[1:] - pts.xyz[:-1]
    L = np.linalg.norm(chord, axis=1)
    e1 = chord / L[:, None]
    h = pts.high_side[:-1] + pts.high_side[1:]
    # project the nodes' mean high side normal to the chord (defined in vertical hole too)
    h -= np.sum(h * e1, axis=1)[:, None] * e1
    h /= np.linalg.norm(h, axis=1)[:, None]
    e3 = np.cross(e1, h)
    frames = np.stack([e1, h, e3], axis=1)
    contact = np.empty(md.size)
    contact[0] = elem.contact_od[0]
    contact[-1] = elem.contact_od[-1]
    contact[1:-1] = np.maximum(elem.contact_od[:-1], elem.contact_od[1:])
    stab = np.array([int(np.argmin(np.abs(md - c))) for c in ds.stabilizer_centres()], dtype=int)
    mesh = Mesh(md, pts.xyz, pts.frames, hole.at(md), contact, pts, L, np.diff(md), frames, elem,
                mid > _bha_top(ds), stab)
    if L.min() < 0.01:
        log.warning("shortest element is %.3g m (at MD %.1f m)", L.min(), mid[np.argmin(L)])
    log.info("mesh: %d nodes, %d elements", mesh.n_nodes, mesh.n_elements)
    return mesh
