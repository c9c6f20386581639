"""Transient simulation of the whole string: FE model + integrators + top drive + bit–rock.

Quick use::

    from drillstring.case import load_case
    from drillstring.transient import run_transient
    path = run_transient(load_case("examples/jinqian_511_7_h1/case.toml"), "out/run.nc", duration=2.0)
    import xarray as xr; ds = xr.open_dataset(path)

Modules: :mod:`.spec` (the ``[simulation]`` table), :mod:`.build` (case → FE models),
:mod:`.static` (starting equilibrium), :mod:`.bitrock`, :mod:`.topdrive`, :mod:`.problem`
(integrator adapter), :mod:`.run` (driver), :mod:`.output` (streamed netCDF, checkpoints),
:mod:`.postprocess` (pure functions of a results dataset), :mod:`.figures`.
"""
# names imported on first use (drillstring._lazy): `import drillstring.transient.spec` (what
# `drillstring check` needs) does not pull in the stepping loop, numba and xarray
from .._lazy import exports

__getattr__, __dir__, __all__ = exports(__name__, {
    **dict.fromkeys(["SimulationSpec", "simulation_spec"], ".spec"),
    **dict.fromkeys(["prepare", "run_transient", "Prepared"], ".run"),
})
