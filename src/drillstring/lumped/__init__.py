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
from .derive import Derived, derive
from .figures import plot_lumped, plot_study
from .from_case import lumped_from_case
from .params import LumpedParameters, lumped_parameters
from .postprocess import summary
from .results import load, parameters_of, run_lumped, save

__all__ = ["LumpedParameters", "lumped_parameters", "Derived", "derive", "run_lumped", "save",
           "load", "parameters_of", "plot_lumped", "plot_study", "summary", "lumped_from_case"]
