"""From a :class:`~drillstring.case.Case` to the soft-string model's arrays and load cases.

Only attribute access on the case objects (see docs/CONTRACT.md), so this module does not
import the case package. The load cases are the shared ones of :mod:`drillstring.operations`
(the FE reads the same); the weights use the case's ``g``.
"""
from __future__ import annotations

import numpy as np

from ..operations import DEFAULT_RPM, DEFAULT_TRIP_SPEED, case_load_cases, gravity
from .stations import StationModel, build_stations

__all__ = ["case_stations", "case_load_cases", "DEFAULT_TRIP_SPEED", "DEFAULT_RPM"]


def case_stations(case, *, spacing: float = 1.0, bit_depth: float | None = None) -> StationModel:
    """Stations of ``case`` with the bit at ``bit_depth`` (default: the string's bit depth)."""
    ds = case.drillstring()
    return build_stations(case.trajectory(), case.hole(), ds, bit_md=bit_depth,
                          mud_density=float(case.mud.density), spacing=spacing, g=gravity(case),
                          string_bit_md=float(ds.bit_md), string_top_md=float(ds.bit_md) - float(ds.length),
                          string_breaks=np.asarray(ds.boundaries, dtype=float),
                          reaches_surface=bool(ds.reaches_surface))
