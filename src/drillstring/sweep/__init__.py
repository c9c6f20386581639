"""Parameter studies: a grid of cases through a Dask client into one Dataset, and maps of it.

Quick use::

    from drillstring.case import load_case
    from drillstring.sweep import run_sweep
    case = load_case("examples/jinqian_511_7_h1/case.toml")
    ds = run_sweep(case, {"operation.friction": [0.2, 0.25, 0.3]}, "tnd", out="out/sweep_mu")
    ds["hook_load_pick_up_N"]           # one value per friction coefficient

Modules: :mod:`.grid` (swept fields, ``--vary`` specs with units), :mod:`.analyses` (the
per-case analyses, a registry), :mod:`.summaries` (the scalar metrics of each), :mod:`.records`
(atomic per-case records keyed by the case hash), :mod:`.execute` (Dask execution, resume,
retries), :mod:`.dataset` (records → Dataset, CSV), :mod:`.maps` (heatmaps, safe window).
"""
from .analyses import Analysis, AnalysisUnavailable, analysis_names, get_analysis, register_analysis
from .dataset import gather
from .execute import run_sweep
from .grid import Axis, Grid, parse_vary

__all__ = ["run_sweep", "gather", "Grid", "Axis", "parse_vary", "Analysis", "AnalysisUnavailable",
           "analysis_names", "get_analysis", "register_analysis"]
