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
# names imported on first use (drillstring._lazy): the physics does not import the figures
# (matplotlib) nor the tables (xarray) until they are asked for
from .._lazy import exports

__getattr__, __dir__, __all__ = exports(__name__, {
    **dict.fromkeys(["evaluate", "evaluate_case", "max_wob"], ".analysis"),
    **dict.fromkeys(["Broomstick", "broomstick", "broomstick_case"], ".broomstick"),
    **dict.fromkeys(["BucklingLimits", "HelicalModel", "limits"], ".buckling"),
    **dict.fromkeys(["plot_broomstick", "plot_force_torque", "plot_side_force", "save_all"], ".figures"),
    **dict.fromkeys(["LOAD_CASE_NAMES", "LoadCase", "combined", "standard_load_cases"], ".loadcases"),
    **dict.fromkeys(["LoadCaseResult", "TndResult"], ".result"),
    **dict.fromkeys(["StationModel", "build_stations"], ".stations"),
})
