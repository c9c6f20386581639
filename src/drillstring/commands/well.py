"""``drillstring well CASE``: trajectory table, well figures and string schematic."""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..case import load_case
from ..plots.well_figures import well_figures
from ._common import console, default_out, print_table, write_csv


def well(case_file: Path = typer.Argument(..., help="Case file (TOML)."),
         out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output folder (default out/<case>/well)."),
         every: int = typer.Option(1, help="Print every N-th station.")) -> None:
    """Print the survey table of CASE; write it as CSV with the well figures."""
    case = load_case(case_file)
    out = out or default_out(case_file, "well")
    traj = case.trajectory()
    table = traj.table()
    rows = [{k: float(v[i]) for k, v in table.items()} for i in range(traj.md.size)]
    print_table(f"{case.name}: trajectory (minimum curvature)", rows[::max(1, every)])
    write_csv(out / "trajectory.csv", rows)
    write_csv(out / "string.csv", case.drillstring().summary())
    files = well_figures(case, out)
    console.print(f"wrote {out / 'trajectory.csv'}, {out / 'string.csv'} and {len(files)} figures to {out}/")


def register(app: typer.Typer) -> None:
    app.command("well")(well)
