"""Load cases of a torque-and-drag check: kept as a name for :mod:`drillstring.operations`.

The load cases, their table and their sign conventions live in :mod:`drillstring.operations`,
the one vocabulary the soft string, the FE and the transient share; this module re-exports it
so ``from drillstring.tnd.loadcases import LoadCase`` keeps working.
"""
from __future__ import annotations

from ..operations import LOAD_CASE_NAMES, LoadCase, combined, standard_load_cases

__all__ = ["LoadCase", "standard_load_cases", "combined", "LOAD_CASE_NAMES"]
