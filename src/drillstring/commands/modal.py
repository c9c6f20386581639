"""``drillstring modal CASE``: natural frequencies, Campbell diagram and critical speeds.

Modes are linearized about the rotating static equilibrium (its axial force and the contact
points as springs). Prints the first modes and the critical speeds, writes into ``--out``:
``modal.nc`` (:class:`~drillstring.fem.results.ModalResult`), ``modes.csv`` (tidy over mode and rpm),
``critical_speeds.csv``, ``bha_modes.csv`` (the BHA clamped at the top of its window),
``campbell.png`` and ``mode_shapes.png``. About a state past buckling the modes are flagged
as not physical and no critical speed is given.
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np
import typer

from ..case import load_case
from ._common import console, parse_floats, print_table
from ._files import claim, default_out


def modal(case_file: Path = typer.Argument(..., help="Case file (TOML)."),
          out: Optional[Path] = typer.Option(None, "--out", "-o",
                                             help="Folder for results and figures (default out/<case>/modal)."),
          modes: int = typer.Option(20, help="Number of modes."),
          rpm: str = typer.Option("", help="Spin speeds of the Campbell diagram (rpm, comma-separated); "
                                           "default 0 to twice the case's rpm."),
          orders: str = typer.Option("1", help="Excitation orders (1 = unbalance; bit blades, motor lobes …)."),
          about: str = typer.Option("static", help="'static' (about the rotating equilibrium) or 'unloaded'."),
          units: Optional[str] = typer.Option(None, "--units", help="Figure units: si or field (default: the "
                                                                    "case's display_units)."),
          ) -> None:
    """Modes, Campbell diagram and critical speeds of CASE."""
    from ..fem.analysis import modal_analysis
    from ..fem.figures import modal_figures
    case = load_case(case_file)
    from ..display_units import display_units
    u = display_units(units, case)
    speeds = parse_floats(rpm, "--rpm") if rpm else None
    n_speeds = len(speeds) if speeds else 9
    with console.status(f"modal: {modes} modes about the {about} state, Campbell sweep over {n_speeds} spin "
                        "speeds (the FE static solve comes first)"):
        res = modal_analysis(case, n_modes=modes, rpm=speeds, orders=parse_floats(orders, "--orders"), about=about)
    bha = res.bha_energy if res.bha_energy is not None else [float("nan")] * res.frequency.shape[1]
    rows = [{"mode": j + 1, "frequency Hz": float(res.frequency[0, j]), "kind": str(res.kind[0, j]),
             f"Hz at {res.rpm[-1]:g} rpm": float(res.frequency[-1, j]), "whirl": str(res.whirl[-1, j]),
             "BHA energy %": 100 * float(bha[j])}
            for j in range(res.frequency.shape[1])]
    physical = res.physical
    title = f"{case.name}: natural frequencies at {res.rpm[0]:g} rpm ({about})"
    if not physical:
        title += " — NOT PHYSICAL (state past buckling)"
    print_table(title, rows, "{:.4f}")
    crit = [{"order": c["order"], "rpm": c["rpm"], "frequency Hz": c["frequency_hz"], "mode": c["mode"] + 1,
             "kind": c["kind"], "whirl": c["whirl"]} for c in res.critical]
    if not physical:
        console.print(f"[bold red]warning:[/] the static state is past buckling "
                      f"({res.attrs.get('unstable_modes', 0)} mode(s) with ω² < 0): the modes about it are not "
                      "physical and no critical speed is given; try --about unloaded, or a smaller WOB")
    elif crit:
        print_table("critical speeds (order × spin = natural frequency)", crit, "{:.3f}")
    else:
        console.print(f"no critical speed between {res.rpm[0]:g} and {res.rpm[-1]:g} rpm")
    if physical and res.bha_modes is not None:
        orders_ = [float(k) for k in np.atleast_1d(res.attrs.get("orders", [1.0]))]
        print_table(f"BHA modes (BHA clamped at {res.attrs.get('bha_top_md', float('nan')):.1f} m MD)",
                    [{"BHA mode": i + 1, "frequency Hz": float(f), "kind": str(kd),
                      **{f"critical rpm ({k:g}×)": 60 * float(f) / k for k in orders_}}
                     for i, (f, kd) in enumerate(zip(res.bha_modes["frequency"], res.bha_modes["kind"]))], "{:.3f}")
    if out is None:
        out = default_out(case, "modal")
    else:
        claim(out, case)
    ds = res.to_dataset()
    written = [res.save(out / "modal.nc")]
    # CSVs straight from the Dataset: its names and units (name_unit), tidy over (mode, rpm)
    from ..cf import dataset_csv
    keep = [v for v in ("frequency", "kind", "whirl", "mac", "bha_energy_fraction") if v in ds]
    written.append(dataset_csv(ds, out / "modes.csv", keep, ("mode", "rpm")))
    if crit:
        written.append(dataset_csv(ds, out / "critical_speeds.csv",
                                   ("critical_order", "critical_rpm", "critical_frequency", "critical_mode",
                                    "critical_kind", "critical_whirl"), ("critical",)))
    if "bha_frequency" in ds:
        written.append(dataset_csv(ds, out / "bha_modes.csv", ("bha_frequency", "bha_kind"), ("bha_mode",)))
    written += modal_figures(res, out, title=case.name, units=u)
    console.print("wrote " + ", ".join(str(p) for p in written))


def register(app: typer.Typer) -> None:
    """Add the ``modal`` command to the CLI."""
    app.command("modal")(modal)
