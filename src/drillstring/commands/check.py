"""``drillstring check CASE``: validate a case and summarize it."""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np
import typer
from rich.markup import escape

from ..case import load_case
from ..display_units import display_units
from ..mesh import build_mesh
from ._common import console, print_table


def check(case_file: Path = typer.Argument(..., help="Case file (TOML)."),
          units: Optional[str] = typer.Option(None, "--units", help="Units shown: si or field (default: the case's "
                                                                    "display_units).")) -> None:
    """Validate CASE; print the well, hole, string and mesh in brief."""
    case = load_case(case_file)
    u = display_units(units, case)
    traj, hole, ds = case.trajectory(), case.hole(), case.drillstring()
    mesh = build_mesh(case)
    console.print(f"[bold]{escape(case.name)}[/]  ({escape(case.source)})")
    console.print(f"well: TD {u.format(traj.td, 'depth')} MD, {u.format(traj.tvd[-1], 'depth')} TVD, max inclination "
                  f"{np.degrees(traj.inc.max()):.2f}°, max DLS {u.format(traj.dls.max(), 'dls', 2)}")
    print_table("hole", [{"kind": s.kind, u.label("md_top", "depth"): u(s.md_top, "depth"),
                          u.label("md_bottom", "depth"): u(s.md_bottom, "depth"),
                          u.label("diameter", "diameter"): u(s.diameter, "diameter"), "friction": s.friction}
                         for s in hole.sections])
    # the summary's SI columns in display units: key → (name, quantity, SI → summary-unit factor)
    shown = {"od_mm": ("OD", "diameter", 1e-3), "id_mm": ("ID", "diameter", 1e-3),
             "contact_od_mm": ("contact OD", "diameter", 1e-3), "length_m": ("length", "length", 1.0),
             "md_top_m": ("md_top", "depth", 1.0), "md_bottom_m": ("md_bottom", "depth", 1.0),
             "kg_per_m": ("weight", "linear_mass", 1.0)}
    print_table("string (bit first)", [{(u.label(shown[k][0], shown[k][1]) if k in shown else k):
                                        (u(v * shown[k][2], shown[k][1]) if k in shown else v) for k, v in r.items()}
                                       for r in ds.summary()])
    op = case.operation
    console.print(f"operation: WOB {u.format(op.wob, 'force')}, {op.rpm * 60 / (2 * np.pi):.0f} rpm, "
                  f"bit at {u.format(ds.bit_md, 'depth')}, mud {u.format(case.mud.density, 'density', 2)}, "
                  f"model {case.model}")
    s = mesh.summary()
    console.print(f"mesh: {s['nodes']} nodes, {s['elements']} elements ({s['bha_elements']} in the BHA), "
                  f"{s['dof']} DOF, element length {s['min_element_m']:.2f}–{s['max_element_m']:.2f} m")
    # the model's own table is validated too, so `check` catches what `run` would refuse
    # each model's modules imported only for its own cases (scipy, numba: `check` stays quick)
    if case.model == "lumped":
        from ..lumped.from_case import lumped_from_case
        lumped_from_case(case)
    elif case.model == "torsion":
        from ..torsion.spec import torsion_spec
        torsion_spec(case)
    elif case.simulation is not None:
        from ..transient.spec import simulation_spec
        spec = simulation_spec(case)
        from ..transient.monitors import monitor_nodes
        monitor_nodes(mesh, spec)   # node numbers inside the transient mesh (mesh_of(case) is this build_mesh(case))
        if spec.integrator == "central_difference":  # its stability limit needs the model: build it
            from ..transient import prepare
            prepare(case, spec)
    console.print(f"[green]case is valid[/] (model {case.model})")


def register(app: typer.Typer) -> None:
    app.command("check")(check)
