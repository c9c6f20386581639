"""``drillstring plot RESULT``: the figures of a results file (transient FE or lumped run)."""
from __future__ import annotations

from pathlib import Path

import typer

from ..errors import CaseError
from ._common import console


def plot(result: Path = typer.Argument(..., help="Results file (netCDF) of `drillstring run`."),
         out: Path = typer.Option(None, "--out", "-o", help="Folder for the figures; default: beside RESULT."),
         units: str = typer.Option(None, "--units", help="Figure units: si or field (default: the run's case "
                                                         "display_units, else si)."),
         ) -> None:
    """Figures of RESULT: orbits, whirl, spin, forces at monitors, profiles along MD, hook load
    (a transient run); or the figures of a static.nc / modal.nc result."""
    import xarray as xr
    if not result.exists():
        raise CaseError("RESULT", str(result), "no such file")
    out = result.with_suffix("") if out is None else out
    try:
        ds = xr.open_dataset(result, engine="h5netcdf")
    except (OSError, ValueError) as exc:
        raise CaseError("RESULT", str(result), f"not a readable netCDF results file ({exc})") from None
    analysis = ds.attrs.get("analysis")
    u = _units(units, ds)
    if analysis in ("static", "modal"):   # a result of `drillstring static` / `modal`: its own figures
        ds.close()
        from ..fem.figures import modal_figures, static_figures
        from ..fem.results import ModalResult, StaticResult
        res = (StaticResult if analysis == "static" else ModalResult).load(result)
        title = ds.attrs.get("case_name", "")
        paths = (static_figures(res, out, None, title=title, units=u) if analysis == "static"
                 else modal_figures(res, out, title=title, units=u))
        console.print("wrote " + ", ".join(str(p) for p in paths))
        return
    if ds.attrs.get("model") != "torsion" and "time" not in ds.variables and "time" not in ds.dims:
        ds.close()
        raise CaseError("RESULT", str(result), f"is not a results file of drillstring run, static or modal "
                                               f"(analysis = {analysis!r}, no time series)")
    with ds:
        if ds.attrs.get("model") == "torsion":
            from ..torsion.figures import plot_torsion
            paths = plot_torsion(ds.load(), out, units=u)
        elif "case_json" in ds.attrs and "monitor_node" in ds:
            from ..transient.figures import plot_transient
            paths = plot_transient(ds, out, units=u)
        else:
            from ..lumped import plot_lumped
            paths = plot_lumped(ds.load(), out, units=u)
    console.print("wrote " + ", ".join(str(p) for p in paths))


def _units(system, ds):
    """The display units: ``--units``, else the ``display_units`` of the case a run was made of."""
    import json
    from types import SimpleNamespace

    from ..display_units import display_units
    try:
        default = json.loads(ds.attrs.get("case_json", "{}")).get("display_units")
    except (TypeError, ValueError):
        default = None
    return display_units(system, SimpleNamespace(display_units=default))


def register(app: typer.Typer) -> None:
    """Add the ``plot`` command to the CLI."""
    app.command("plot")(plot)
