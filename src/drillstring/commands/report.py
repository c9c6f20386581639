"""``drillstring report CASE``: the main job — every quick analysis of a case in one folder.

Runs, in order, ``check``, ``well`` (trajectory, figures, string schematic), ``tnd`` (soft-string
torque and drag, buckling, broomstick), ``static`` (FE stiff-string equilibrium with contact)
and ``modal`` (natural frequencies, Campbell diagram, critical speeds), each into its own
sub-folder of ``--out``. The time-domain simulation is separate (``drillstring run``).
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ._common import console

STAGES = ("well", "tnd", "static", "modal")


def register(app: typer.Typer) -> None:
    """Add ``report``; it runs the other registered commands through ``app`` itself."""

    @app.command("report")
    def report(case_file: Path = typer.Argument(..., help="Case file (TOML)."),
               out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output folder (default out/<case>)."),
               skip: str = typer.Option("", help="Comma-separated stages to skip (well, tnd, static, modal)."),
               ) -> None:
        """Validate CASE and run well, tnd, static and modal into one output folder."""
        out = out or Path("out") / Path(case_file).resolve().parent.name
        skipped = {s.strip() for s in skip.split(",") if s.strip()}
        unknown = skipped - set(STAGES)
        if unknown:
            from ..errors import CaseError
            raise CaseError("--skip", ",".join(sorted(unknown)), f"stages are {', '.join(STAGES)}")
        app(["check", str(case_file)], standalone_mode=False)
        for stage in STAGES:
            if stage in skipped:
                continue
            console.rule(f"[bold]{stage}")
            app([stage, str(case_file), "--out", str(out / stage)], standalone_mode=False)
        console.print(f"[green]report written to {out}/[/]")
