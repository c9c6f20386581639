"""Building a torsional model from segment tables or from a ``Case``."""
from __future__ import annotations

import logging

import numpy as np

from drillstring.errors import CaseError
from drillstring.operations import case_rpm, gravity
from drillstring.torsion.friction import SoftStringFriction
from drillstring.torsion.model import TorsionModel, segment_nodes, string_from_arrays
from drillstring.torsion.topdrive import ImposedSpeed, PITopDrive, SpeedRamp

log = logging.getLogger(__name__)


def model_from_segments(lengths, od, id, G, rho, survey_md, survey_inc, friction: SoftStringFriction,
                        top: ImposedSpeed | PITopDrive, max_element: float = 25.0,
                        viscous_rate: float = 0.0, g: float = 9.80665, mass: str = "consistent",
                        bit_inertia: float = 0.0) -> TorsionModel:
    """Torsional model of consecutive uniform segments listed from the surface down.

    lengths, od, id, G, rho: one value per segment (m, m, m, Pa, kg/m^3); survey_md, survey_inc:
    inclination profile (m, rad), linearly interpolated at the nodes; max_element: longest element
    (m); viscous_rate: k (1/s) of a viscous torque per metre rho J k omega.
    """
    lengths = np.asarray(lengths, dtype=float)
    nseg = lengths.size
    props = {}
    for name, val in (("od", od), ("id", id), ("G", G), ("rho", rho)):
        arr = np.broadcast_to(np.asarray(val, dtype=float), (nseg,))
        props[name] = arr
    md, seg = segment_nodes(lengths, max_element)
    survey_md = np.asarray(survey_md, dtype=float)
    if survey_md.size < 1 or md[-1] > survey_md[-1] + 1e-6:
        raise CaseError("torsion.survey_md", survey_md[-1] if survey_md.size else None,
                        f"a survey reaching the bit (MD {md[-1]:g} m)")
    inc = np.interp(md, survey_md, np.asarray(survey_inc, dtype=float))
    odv, idv = props["od"][seg], props["id"][seg]
    J = np.pi / 32.0 * (odv ** 4 - idv ** 4)
    if not (viscous_rate >= 0.0 and np.isfinite(viscous_rate)):
        raise CaseError("torsion.viscous_rate", viscous_rate, "a finite rate >= 0 1/s")
    string = string_from_arrays(md, odv, idv, props["G"][seg], props["rho"][seg], inc, friction.mu,
                                g=g, viscous_damping=props["rho"][seg] * J * viscous_rate)
    return TorsionModel(string, friction, top, mass=mass, bit_inertia=bit_inertia)


def model_from_case(case, friction: SoftStringFriction | None = None,
                    top: ImposedSpeed | PITopDrive | None = None, max_element: float = 25.0,
                    viscous_rate: float = 0.0, mass: str = "consistent") -> TorsionModel:
    """Torsional model of a case's string (``drillstring.case.Case``), bit off bottom.

    Nodes at every component boundary, elements no longer than ``max_element`` (m). Per element:
    OD, ID, G, rho and polar moment from ``case.drillstring().at`` (tool joints ignored, as in the
    soft-string formula), inclination from the trajectory, static friction coefficient from the
    hole along MD (``case.hole().at``). ``friction`` supplies f_rat, omega_c and the transition
    (its mu is overridden by the hole's coefficient); ``top`` defaults to an imposed ramp to
    ``case.operation.rpm`` over 1 s.
    """
    ds = case.drillstring()
    edges = np.unique(np.asarray(ds.boundaries, dtype=float))
    edges = edges[(edges >= ds.top_md - 1e-9) & (edges <= ds.bit_md + 1e-9)]
    seg_len = np.diff(edges)
    keep = seg_len > 1e-6
    md_nodes = [edges[:1]]
    for top_md, L in zip(edges[:-1][keep], seg_len[keep]):
        k = max(1, int(np.ceil(L / max_element - 1e-9)))
        md_nodes.append(top_md + L * np.arange(1, k + 1) / k)
    md = np.concatenate(md_nodes)
    mid = 0.5 * (md[:-1] + md[1:])
    p = ds.at(mid)
    inc = case.trajectory().at(md).inc
    mu = case.hole().at(mid).friction
    friction = SoftStringFriction() if friction is None else friction
    if top is None:
        top = ImposedSpeed(SpeedRamp(case_rpm(case), 1.0))
    if not (viscous_rate >= 0.0 and np.isfinite(viscous_rate)):
        raise CaseError("torsion.viscous_rate", viscous_rate, "a finite rate >= 0 1/s")
    string = string_from_arrays(md - md[0], p.od, p.id, p.G, p.rho, inc, mu, g=gravity(case),
                                viscous_damping=p.rho * p.polar * viscous_rate)
    log.info("torsion model of %s: %d elements over %.1f m", case.name, md.size - 1, md[-1] - md[0])
    return TorsionModel(string, friction, top, mass=mass)
