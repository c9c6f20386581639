"""Lumped-parameter 8-DOF model of the drill string and BHA below the neutral point (seed 001).

Quick use::

    from drillstring.lumped import LumpedParameters, run_lumped, plot_lumped
    ds = run_lumped(LumpedParameters(wob="60 kN"), t_end=20.0)
    plot_lumped(ds, "out/")

Modules: :mod:`.params` (validated inputs, Table 1), :mod:`.derive` (masses, stiffnesses,
fluid terms), :mod:`.equations` (compiled right-hand side, eqs. 1-13), :mod:`.solver`
(adaptive integration), :mod:`.postprocess` (whirl, stick-slip, bounce), :mod:`.results`
(xarray Dataset, netCDF), :mod:`.figures` (Figs. 3-6), :mod:`.from_case` (parameters from a
:class:`~drillstring.case.Case`).
"""
# names imported on first use (drillstring._lazy): `import drillstring.lumped.from_case` (what
# `drillstring check` needs) pulls in neither matplotlib nor the solver
from .._lazy import exports

__getattr__, __dir__, __all__ = exports(__name__, {
    **dict.fromkeys(["LumpedParameters", "lumped_parameters"], ".params"),
    **dict.fromkeys(["Derived", "derive"], ".derive"),
    **dict.fromkeys(["run_lumped", "save", "load", "parameters_of"], ".results"),
    **dict.fromkeys(["plot_lumped", "plot_study"], ".figures"),
    "summary": ".postprocess",
    "lumped_from_case": ".from_case",
})
