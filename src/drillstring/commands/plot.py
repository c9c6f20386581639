"""``drillstring plot RESULT``: the figures of a results file (transient FE or lumped run)."""
from __future__ import annotations

from pathlib import Path

import typer
import xarray as xr

from ..errors import CaseError
from ._common import console


def plot(result: Path = typer.Argument(..., help="Results file (netCDF) of `drillstring run`."),
         out: Path = typer.Option(None, "--out", "-o", help="Folder for the figures; default: beside RESULT."),
         ) -> None:
    """Figures of RESULT: orbits, whirl, spin, forces at monitors, profiles along MD, hook load."""
    if not result.exists():
        raise CaseError("RESULT", str(result), "no such file")
    out = result.with_suffix("") if out is None else out
    try:
        ds = xr.open_dataset(result, engine="h5netcdf")
    except (OSError, ValueError) as exc:
        raise CaseError("RESULT", str(result), f"not a readable netCDF results file ({exc})") from None
    with ds:
        if ds.attrs.get("model") == "torsion":
            from ..torsion.figures import plot_torsion
            paths = plot_torsion(ds.load(), out)
        elif "case_json" in ds.attrs and "monitor_node" in ds:
            from ..transient.figures import plot_transient
            paths = plot_transient(ds, out)
        else:
            from ..lumped import plot_lumped
            paths = plot_lumped(ds.load(), out)
    console.print("wrote " + ", ".join(str(p) for p in paths))


def register(app: typer.Typer) -> None:
    """Add the ``plot`` command to the CLI."""
    app.command("plot")(plot)
