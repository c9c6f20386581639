"""``drillstring check CASE``: validate a case and summarize it."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import typer
from rich.markup import escape

from ..case import load_case
from ..lumped.from_case import lumped_from_case
from ..mesh import build_mesh
from ..torsion.spec import torsion_spec
from ..transient.spec import simulation_spec
from ._common import console, print_table


def check(case_file: Path = typer.Argument(..., help="Case file (TOML).")) -> None:
    """Validate CASE; print the well, hole, string and mesh in brief."""
    case = load_case(case_file)
    traj, hole, ds = case.trajectory(), case.hole(), case.drillstring()
    mesh = build_mesh(case)
    console.print(f"[bold]{escape(case.name)}[/]  ({escape(case.source)})")
    console.print(f"well: TD {traj.td:.1f} m MD, {traj.tvd[-1]:.1f} m TVD, max inclination "
                  f"{np.degrees(traj.inc.max()):.2f}°, max DLS {traj.dls_deg_per_30m.max():.2f}°/30 m")
    print_table("hole", [{"kind": s.kind, "md_top_m": s.md_top, "md_bottom_m": s.md_bottom,
                          "diameter_mm": s.diameter * 1e3, "friction": s.friction} for s in hole.sections])
    print_table("string (bit first)", ds.summary())
    op = case.operation
    console.print(f"operation: WOB {op.wob / 1e3:.1f} kN, {op.rpm * 60 / (2 * np.pi):.0f} rpm, "
                  f"bit at {ds.bit_md:.1f} m, mud {case.mud.density:.0f} kg/m³, model {case.model}")
    s = mesh.summary()
    console.print(f"mesh: {s['nodes']} nodes, {s['elements']} elements ({s['bha_elements']} in the BHA), "
                  f"{s['dof']} DOF, element length {s['min_element_m']:.2f}–{s['max_element_m']:.2f} m")
    # the model's own table is validated too, so `check` catches what `run` would refuse
    if case.model == "lumped":
        lumped_from_case(case)
    elif case.model == "torsion":
        torsion_spec(case)
    elif case.simulation is not None:
        spec = simulation_spec(case)
        from ..transient.build import mesh_of, monitor_nodes
        monitor_nodes(mesh_of(case), spec)          # node numbers inside the transient mesh
        if spec.integrator == "central_difference":  # its stability limit needs the model: build it
            from ..transient import prepare
            prepare(case, spec)
    console.print(f"[green]case is valid[/] (model {case.model})")


def register(app: typer.Typer) -> None:
    app.command("check")(check)
