"""Soft-string torque and drag (Johancsik et al., SPE 11380) and buckling limits.

Quick use::

    from drillstring.case import load_case
    from drillstring.tnd import evaluate_case
    res = evaluate_case(load_case("examples/jinqian_511_7_h1/case.toml"))
    res.hook_loads()            # N per load case
    res.to_csv("tnd.csv")       # tidy: one row per MD per load case

The physics works on plain arrays (:class:`StationModel`, :func:`evaluate`) so it can be used
and tested without a case file.
"""
from .analysis import evaluate, evaluate_case, max_wob
from .broomstick import Broomstick, broomstick, broomstick_case
from .buckling import BucklingLimits, HelicalModel, limits
from .figures import plot_broomstick, plot_force_torque, plot_side_force, save_all
from .loadcases import LOAD_CASE_NAMES, LoadCase, combined, standard_load_cases
from .result import LoadCaseResult, TndResult
from .stations import StationModel, build_stations

__all__ = ["evaluate", "evaluate_case", "max_wob", "Broomstick", "broomstick", "broomstick_case",
           "BucklingLimits", "HelicalModel", "limits", "plot_broomstick", "plot_force_torque",
           "plot_side_force", "save_all", "LOAD_CASE_NAMES", "LoadCase", "combined",
           "standard_load_cases", "LoadCaseResult", "TndResult", "StationModel", "build_stations"]
