"""``drillstring tnd CASE``: soft-string torque and drag, buckling limits and a broomstick chart.

Prints hook loads and surface torques per load case (rich table) and writes into ``--out``
(default ``out/<case>/tnd/``): ``tnd.nc`` (the CF Dataset of :meth:`TndResult.to_dataset`),
``tnd.csv`` (tidy: one row per MD per load case, headers ``name_unit`` as in the Dataset),
``tnd_summary.csv``, ``broomstick.csv`` / ``broomstick.nc`` and the figures ``force_torque.png``,
``side_force.png``, ``broomstick.png`` (with ``--log LOG``: the rig log's samples on it).
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from rich.table import Table

from ..case import load_case
from ..display_units import display_units
from ..tnd.buckling import HelicalModel
from ._common import console, parse_floats
from ._files import claim, default_out



def tnd(case_file: Path = typer.Argument(..., help="Case file (TOML)."),
        out: Optional[Path] = typer.Option(None, "--out", "-o",
                                           help="Folder for the CSV files and figures (default out/<case>/tnd)."),
        spacing: float = typer.Option(1.0, help="Station spacing (m)."),
        friction: Optional[float] = typer.Option(None, help="Override the friction coefficient everywhere."),
        helical: HelicalModel = typer.Option(HelicalModel.CHEN, help="Helical buckling criterion."),
        helical_contact: bool = typer.Option(True, help="Add Mitchell's helical wall force to the drag."),
        frictions: str = typer.Option("0.1,0.2,0.3,0.4", help="Friction coefficients of the broomstick chart."),
        depths: int = typer.Option(50, help="Number of bit depths in the broomstick chart (0: no chart)."),
        units: Optional[str] = typer.Option(None, "--units", help="Table units: si or field (default: the case's "
                                                                  "display_units)."),
        log: Optional[Path] = typer.Option(None, "--log", help="A rig log (CSV with units in the header, LAS): its "
                                                               "samples on the broomstick chart by load case "
                                                               "(see drillstring calibrate)."),
        ) -> None:
    """Soft-string torque and drag of CASE for the standard load cases."""
    from ..tnd import broomstick_case, evaluate_case, save_all   # numba, matplotlib: when run
    case = load_case(case_file)
    u = display_units(units, case)
    res = evaluate_case(case, spacing=spacing, friction=friction, helical_model=helical,
                        helical_contact=helical_contact)
    table = Table(title=f"{case.name}: soft-string torque and drag (bit at {u.format(res.md[-1], 'depth')})")
    table.add_column("load case", no_wrap=True)
    for col in (u.label("WOB", "force"), u.label("hook load", "force"), u.label("torque", "torque"),
                u.label("drag", "force"), u.label("sin. buckled", "depth"), u.label("hel. buckled", "depth"), "lock-up"):
        table.add_column(col, justify="right")
    for row in res.summary_rows():
        table.add_row(row["load_case"], f"{u(row['wob_N'], 'force'):.1f}", f"{u(row['hook_load_N'], 'force'):.2f}",
                      f"{u(row['surface_torque_N_m'], 'torque'):.2f}", f"{u(row['drag_N'], 'force'):.2f}",
                      f"{u(row['sinusoidal_buckled_m'], 'depth'):.0f}", f"{u(row['helical_buckled_m'], 'depth'):.0f}",
                      "yes" if row["lockup"] else "")
    console.print(table)
    if out is None:
        out = default_out(case, "tnd")
    else:
        claim(out, case)
    res.to_dataset().to_netcdf(out / "tnd.nc", engine="h5netcdf")
    written = [out / "tnd.nc", u.convert_csv(res.to_csv(out / "tnd.csv")),
               u.convert_csv(res.summary_csv(out / "tnd_summary.csv"))]      # SI unless --units field
    broom = None
    if not case.string.reaches_surface:
        console.print("the string does not reach surface (BHA-only case): 'hook load' is the force at its top; "
                      "no broomstick chart")
    elif depths > 0:
        broom = broomstick_case(case, frictions=parse_floats(frictions, "--frictions"), n_depths=depths,
                                helical_model=helical, helical_contact=helical_contact)
        written.append(u.convert_csv(broom.to_csv(out / "broomstick.csv")))
        broom.to_dataset().to_netcdf(out / "broomstick.nc", engine="h5netcdf")
        written.append(out / "broomstick.nc")
    measured = None
    if log is not None:
        from ..field import check_depths, classify, read_log
        from ..field.figures import measured_points
        lg = read_log(log)
        check_depths(lg, case.td)
        measured = measured_points(classify(lg), lg)
        if broom is None:
            console.print("--log: no broomstick chart to draw the log on")
    written += save_all(res, out, broom, title=case.name, units=u, measured=measured)
    console.print("wrote " + ", ".join(str(p) for p in written))


def register(app: typer.Typer) -> None:
    """Add the ``tnd`` command to the CLI."""
    app.command("tnd")(tnd)
