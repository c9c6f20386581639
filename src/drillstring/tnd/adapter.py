"""From a :class:`~drillstring.case.Case` to the soft-string model's arrays and load cases.

Only attribute access on the case objects (see docs/CONTRACT.md), so this module does not
import the case package.
"""
from __future__ import annotations

import numpy as np

from .loadcases import LoadCase, standard_load_cases
from .stations import StationModel, build_stations

__all__ = ["case_stations", "case_load_cases", "DEFAULT_TRIP_SPEED", "DEFAULT_RPM"]

DEFAULT_TRIP_SPEED = 0.3   # m/s, back-reaming hook speed when the case gives none (~1000 m/h)
DEFAULT_RPM = 2 * np.pi    # rad/s (60 rpm), rotating cases when the case gives none


def case_stations(case, *, spacing: float = 1.0, bit_depth: float | None = None) -> StationModel:
    """Stations of ``case`` with the bit at ``bit_depth`` (default: the string's bit depth)."""
    ds = case.drillstring()
    return build_stations(case.trajectory(), case.hole(), ds, bit_md=bit_depth,
                          mud_density=float(case.mud.density), spacing=spacing,
                          string_bit_md=float(ds.bit_md), string_top_md=float(ds.bit_md) - float(ds.length),
                          string_breaks=np.asarray(ds.boundaries, dtype=float),
                          reaches_surface=bool(ds.reaches_surface))


def case_load_cases(case) -> tuple[LoadCase, ...]:
    """The standard load cases with the case's WOB, torque on bit, rpm and hook speed."""
    op = case.operation
    rpm = float(getattr(op, "rpm", 0.0) or 0.0)
    speed = abs(float(getattr(op, "hook_speed", 0.0) or 0.0))
    return standard_load_cases(wob=float(getattr(op, "wob", 0.0) or 0.0),
                               tob=float(getattr(op, "torque_on_bit", 0.0) or 0.0),
                               rpm=rpm if rpm > 0 else DEFAULT_RPM,
                               trip_speed=speed if speed > 0 else DEFAULT_TRIP_SPEED)
