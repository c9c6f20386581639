"""``drillstring well CASE``: trajectory table, well figures and string schematic."""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..case import load_case
from ..display_units import display_units
from ._common import console, print_table
from ._files import claim, default_out, write_csv

#: trajectory table columns: (name, unit) of each column of ``Trajectory.table()``, in order
_TRAJ = {"md_m": ("md", "m"), "inc_deg": ("inclination", "degree"), "azi_deg": ("azimuth", "degree"),
         "tvd_m": ("tvd", "m"), "north_m": ("north", "m"), "east_m": ("east", "m"),
         "dls_deg_per_30m": ("dls", "degree/(30 m)"), "build_deg_per_30m": ("build_rate", "degree/(30 m)"),
         "turn_deg_per_30m": ("turn_rate", "degree/(30 m)")}
#: string table columns: (name, unit) of each key of ``DrillString.summary()``
_STRING = {"#": ("index", None), "component": ("component", None), "kind": ("kind", None),
           "od_mm": ("od", "mm"), "id_mm": ("id", "mm"), "contact_od_mm": ("contact_od", "mm"),
           "length_m": ("length", "m"), "md_top_m": ("md_top", "m"), "md_bottom_m": ("md_bottom", "m"),
           "kg_per_m": ("linear_mass", "kg/m")}


def _headed(rows, names):
    """Rows keyed ``name_unit`` (the CSV header style) from rows keyed by the tables' own keys."""
    from ..cf import header
    return [{header(*names.get(k, (k, None))): v for k, v in r.items()} for r in rows]


def well(case_file: Path = typer.Argument(..., help="Case file (TOML)."),
         out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output folder (default out/<case>/well)."),
         every: int = typer.Option(1, help="Print every N-th station."),
         units: Optional[str] = typer.Option(None, "--units", help="Table units: si or field (default: the case's "
                                                                   "display_units).")) -> None:
    """Print the survey table of CASE; write it as CSV with the well figures."""
    from ..plots.well_figures import well_figures
    case = load_case(case_file)
    u = display_units(units, case)
    if out is None:
        out = default_out(case, "well")
    else:
        claim(out, case)
    traj = case.trajectory()
    table = traj.table()
    rows = [{k: float(v[i]) for k, v in table.items()} for i in range(traj.md.size)]
    shown = [(u.label("MD", "depth"), traj.md, "depth"), (u.label("inc", "angle"), traj.inc, "angle"),
             (u.label("azi", "angle"), traj.azi, "angle"), (u.label("TVD", "depth"), traj.tvd, "depth"),
             (u.label("north", "depth"), traj.north, "depth"), (u.label("east", "depth"), traj.east, "depth"),
             (u.label("DLS", "dls"), traj.dls, "dls")]
    table_rows = [{name: float(u(v[i], q)) for name, v, q in shown} for i in range(traj.md.size)]
    print_table(f"{case.name}: trajectory (minimum curvature)", table_rows[::max(1, every)])
    write_csv(out / "trajectory.csv", u.csv_rows(_headed(rows, _TRAJ)))     # SI unless --units field
    write_csv(out / "string.csv", u.csv_rows(_headed(case.drillstring().summary(), _STRING)))
    files = well_figures(case, out, u)
    console.print(f"wrote {out / 'trajectory.csv'}, {out / 'string.csv'} and {len(files)} figures to {out}/")


def register(app: typer.Typer) -> None:
    app.command("well")(well)
