"""``drillstring modal CASE``: natural frequencies, Campbell diagram and critical speeds.

Modes are linearized about the rotating static equilibrium (its axial force and the contact
points as springs). Prints the first modes and the critical speeds, writes into ``--out``:
``modal.nc`` (:class:`~drillstring.fem.results.ModalResult`), ``modes.csv``,
``critical_speeds.csv``, ``campbell.png`` and ``mode_shapes.png``.
"""
from __future__ import annotations

from pathlib import Path

import typer

from ..case import load_case
from ..fem.analysis import modal_analysis
from ..fem.figures import modal_figures
from ._common import console, parse_floats, print_table, write_csv


def modal(case_file: Path = typer.Argument(..., help="Case file (TOML)."),
          out: Path = typer.Option(Path("out/modal"), "--out", "-o", help="Folder for results and figures."),
          modes: int = typer.Option(20, help="Number of modes."),
          rpm: str = typer.Option("", help="Spin speeds of the Campbell diagram (rpm, comma-separated); "
                                           "default 0 to twice the case's rpm."),
          orders: str = typer.Option("1", help="Excitation orders (1 = unbalance; bit blades, motor lobes …)."),
          about: str = typer.Option("static", help="'static' (about the rotating equilibrium) or 'unloaded'."),
          ) -> None:
    """Modes, Campbell diagram and critical speeds of CASE."""
    case = load_case(case_file)
    speeds = parse_floats(rpm, "--rpm") if rpm else None
    res = modal_analysis(case, n_modes=modes, rpm=speeds, orders=parse_floats(orders, "--orders"), about=about)
    rows = [{"mode": j + 1, "frequency Hz": float(res.frequency[0, j]), "kind": str(res.kind[0, j]),
             f"Hz at {res.rpm[-1]:g} rpm": float(res.frequency[-1, j]), "whirl": str(res.whirl[-1, j])}
            for j in range(res.frequency.shape[1])]
    print_table(f"{case.name}: natural frequencies at {res.rpm[0]:g} rpm ({about})", rows, "{:.4f}")
    crit = [{"order": c["order"], "rpm": c["rpm"], "frequency Hz": c["frequency_hz"], "mode": c["mode"] + 1,
             "kind": c["kind"], "whirl": c["whirl"]} for c in res.critical]
    if crit:
        print_table("critical speeds (order × spin = natural frequency)", crit, "{:.3f}")
    else:
        console.print(f"no critical speed between {res.rpm[0]:g} and {res.rpm[-1]:g} rpm")
    out.mkdir(parents=True, exist_ok=True)
    written = [res.save(out / "modal.nc"), write_csv(out / "modes.csv", rows)]
    if crit:
        written.append(write_csv(out / "critical_speeds.csv", crit))
    written += modal_figures(res, out, title=case.name)
    console.print("wrote " + ", ".join(str(p) for p in written))


def register(app: typer.Typer) -> None:
    """Add the ``modal`` command to the CLI."""
    app.command("modal")(modal)
