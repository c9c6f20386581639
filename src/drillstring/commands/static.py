"""``drillstring static CASE``: FE static equilibrium with wall contact for the standard load cases.

Prints hook load and surface torque per load case beside the soft-string values, and writes into
``--out``: ``static.nc`` (the :class:`~drillstring.fem.results.StaticResult`, readable with
xarray), ``static_summary.csv`` and the figures ``deflection.png``, ``contact_force.png``,
``force_torque.png``.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer

from ..case import load_case
from ..display_units import display_units
from ..errors import CaseError
from ._common import console, print_table
from ._files import claim, default_out, write_csv


def static(case_file: Path = typer.Argument(..., help="Case file (TOML)."),
           out: Optional[Path] = typer.Option(None, "--out", "-o",
                                              help="Folder for results and figures (default out/<case>/static)."),
           element_length: Optional[float] = typer.Option(None, help="Override the default element length (m)."),
           soft_string: bool = typer.Option(True, help="Compare with the soft-string model."),
           toolface: float = typer.Option(0.0, help="Toolface of a bent housing (deg from the high side)."),
           bit_tilt: str = typer.Option("free", help="Bit rotation: 'free' (pinned) or 'fixed' (seed 000 eq. 11)."),
           units: Optional[str] = typer.Option(None, "--units", help="Table units: si or field (default: the "
                                                                     "case's display_units)."),
           ) -> None:
    """Stiff-string (FE) static equilibrium of CASE: deflection, contact, axial force, torque, stress."""
    from ..fem.build import FEOptions
    from ..fem.analysis import static_analysis
    from ..fem.figures import static_figures
    case = load_case(case_file)
    u = display_units(units, case)
    if bit_tilt not in ("free", "fixed"):
        raise CaseError("--bit-tilt", bit_tilt, "'free' or 'fixed'")
    opts = FEOptions(element_length=element_length, toolface=math.radians(toolface), bit_tilt=bit_tilt)
    res = static_analysis(case, options=opts)
    if not case.string.reaches_surface:
        console.print("the string does not reach surface (BHA-only case): 'hook load' is the axial force "
                      "at its top")
    soft = None
    if soft_string:
        from ..tnd import evaluate_case
        soft = evaluate_case(case)
    rows, csv_rows = [], []
    q = res.contact_per_length()
    for i, name in enumerate(res.load_cases):
        row = {"load case": name, u.label("hook load", "force"): u(res.hook_load[i], "force"),
               u.label("surface torque", "torque"): u(res.surface_torque[i], "torque")}
        # the CSV: the Dataset's names and units (name_unit), SI
        crow = {"load_case": name, "hook_load_N": float(res.hook_load[i]),
                "surface_torque_N_m": float(res.surface_torque[i])}
        if soft is not None and name in soft.cases:
            row[u.label("soft-string hook", "force")] = u(soft[name].hook_load, "force")
            row[u.label("soft-string torque", "torque")] = u(soft[name].surface_torque, "torque")
            crow["soft_string_hook_load_N"] = soft[name].hook_load
            crow["soft_string_surface_torque_N_m"] = soft[name].surface_torque
        row[u.label("max contact", "force_per_length")] = u(float(q[i].max()), "force_per_length")
        row[u.label("max von Mises", "stress")] = u(float(res.elem["von_mises"][i].max()), "stress")
        row["Newton its"] = int(res.iterations[i])
        crow["max_contact_force_per_length_N_per_m"] = float(q[i].max())
        crow["max_von_mises_Pa"] = float(res.elem["von_mises"][i].max())
        crow["iterations"] = int(res.iterations[i])
        rows.append(row)
        csv_rows.append(crow)
    print_table(f"{case.name}: FE static equilibrium ({res.attrs['nodes']} nodes, "
                f"{res.attrs['solve_seconds']:.1f} s)", rows)
    if out is None:
        out = default_out(case, "static")
    else:
        claim(out, case)
    written = [res.save(out / "static.nc"), write_csv(out / "static_summary.csv", u.csv_rows(csv_rows))]
    written += static_figures(res, out, soft, title=case.name, units=u)
    console.print("wrote " + ", ".join(str(p) for p in written))


def register(app: typer.Typer) -> None:
    """Add the ``static`` command to the CLI."""
    app.command("static")(static)
