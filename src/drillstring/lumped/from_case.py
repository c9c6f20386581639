"""Build :class:`LumpedParameters` from a :class:`~drillstring.case.Case` (``model = "lumped"``).

What the case always provides (the ``[lumped]`` table may still override each of them):

* ``wob``, ``top_drive_speed`` from ``[operation]`` (wob, rpm); ``bit_depth`` = the case's bit MD;
* ``inclination`` at the bit from the trajectory, ``bit_radius`` = hole diameter at the bit / 2;
* ``mud_density``, ``added_mass_coefficient``, ``drag_coefficient`` from ``[mud]``; ``gravity``.

Everything else comes from the ``[lumped]`` table (Table 1 of seed 001 by default). With
``use_case_string=True`` the bodies are taken from the case's string instead: body 1 = the first
drill pipe / heavy-weight above the BHA (body OD/ID, E, G, rho; its contact OD sets s1), body 2
= the components between bit and that pipe (length l2, the longest collar's OD/ID sets s2), the
largest stabilizer blade sets s. For PZ5-2D this is *not* the default: with its 8.5 in collars the
buoyed axial BHA weight (about 46 kN at 60 deg) exceeds the 40 kN base WOB, so the neutral point
would lie inside the BHA, which the model excludes (a CaseError says so).
"""
from __future__ import annotations

import numpy as np

from ..errors import CaseError
from ..operations import case_rpm, case_wob, gravity
from .params import LumpedParameters

__all__ = ["lumped_from_case", "string_fields_from_case"]

_PIPE_KINDS = ("drill_pipe", "heavy_weight")


def string_fields_from_case(case) -> dict[str, float]:
    """Body dimensions and clearances of the lumped model from the case's placed string (SI)."""
    ds = case.drillstring()
    comps = list(ds.components)  # bit first
    k_pipe = next((k for k, c in enumerate(comps) if c.kind in _PIPE_KINDS), None)
    if k_pipe is None or k_pipe == 0:
        raise CaseError("string.component", [c.kind for c in comps],
                        "the lumped model needs a BHA below a drill pipe or heavy-weight pipe")
    pipe = comps[k_pipe]
    bha = comps[:k_pipe]
    hole_r = float(case.hole().at(np.array([ds.bit_md])).diameter[0]) / 2.0
    tubulars = [c for c in bha if c.kind != "bit"]
    if not tubulars:
        raise CaseError("string.component", [c.kind for c in bha], "the BHA needs at least one collar")
    collar = max(tubulars, key=lambda c: c.length)
    stabs = [c for c in bha if c.kind == "stabilizer"]
    out = {
        "string_od": float(pipe.od), "string_id": float(pipe.id),
        "bha_od": float(collar.od), "bha_id": float(collar.id),
        "bha_length": float(sum(c.length for c in bha)),
        "clearance_string": hole_r - float(pipe.contact_od) / 2.0,
        "clearance_bha": hole_r - float(collar.od) / 2.0,
        "youngs_modulus": float(pipe.E), "shear_modulus": float(pipe.G), "steel_density": float(pipe.rho),
    }
    if stabs:
        out["clearance_stabilizer"] = hole_r - max(float(c.contact_od) for c in stabs) / 2.0
    return out


def lumped_from_case(case, use_case_string: bool = False) -> LumpedParameters:
    """Parameters of the lumped model for ``case`` (see the module docstring for the sources)."""
    bit_md = float(case.bit_depth)
    pts = case.trajectory().at(np.array([bit_md]))
    fields: dict[str, object] = {
        "wob": case_wob(case),
        "top_drive_speed": case_rpm(case),
        "bit_depth": bit_md,
        "inclination": float(pts.inc[0]),
        "bit_radius": float(case.hole().at(np.array([bit_md])).diameter[0]) / 2.0,
        "mud_density": float(case.mud.density),
        "added_mass_coefficient": float(case.mud.added_mass_coefficient),
        "drag_coefficient": float(case.mud.drag_coefficient),
        "gravity": gravity(case),
    }
    fields.update(case.lumped or {})
    if use_case_string:  # the bodies come from the string, even where the table gives them
        fields.update(string_fields_from_case(case))
    return LumpedParameters(**fields)
