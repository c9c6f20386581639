"""``drillstring export RESULT --to netcdf``: one netCDF file from a results store.

A transient run writes its results store (``RESULT.store/``, segments and a checksummed
manifest) while it goes, and the single results file ``RESULT`` when it ends. A run killed with
SIGKILL has only the store; this command writes the file from it (every segment checked), so
``xarray.open_dataset`` and the other commands read it.
"""
from __future__ import annotations

from pathlib import Path

import typer

from ..errors import CaseError
from ..output_guard import check_overwritable, lock_output
from ._common import console


def export(result: Path = typer.Argument(..., help="Results file (or its .store folder)."),
           to: str = typer.Option("netcdf", "--to", help="Format: netcdf."),
           out: Path = typer.Option(None, "--out", "-o", help="File to write (default: RESULT itself)."),
           ) -> None:
    """Write the results of RESULT (from its store if the run left one) as one netCDF file."""
    from ..transient.output import consolidate, open_results, store_path
    if to.lower() not in ("netcdf", "nc", "netcdf4"):
        raise CaseError("--to", to, "netcdf (the only export format)")
    result = Path(result)
    if result.name.endswith(".store") and result.is_dir():
        result = result.with_name(result.name[:-len(".store")])
    target = result if out is None else Path(out)
    store = store_path(result)
    if not (store / "drillstring-store.json").is_file():
        ds = open_results(result)     # a results file: check it reads (Fletcher-32), then copy
        if target == result:
            console.print(f"{result} is already one netCDF file ({ds.sizes.get('time', 0)} samples)")
            return
        check_overwritable(target)
        with lock_output(target):
            ds.to_netcdf(target, engine="h5netcdf")
        console.print(f"wrote {target}")
        return
    check_overwritable(target)
    with lock_output(result):   # not while a run writes it
        consolidate(store, target)
    console.print(f"wrote {target} from {store}")


def register(app: typer.Typer) -> None:
    app.command("export")(export)
