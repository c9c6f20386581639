"""``drillstring report CASE``: the main job — every quick analysis of a case in one folder.

Runs, in order, ``check``, ``well`` (trajectory, figures, string schematic), ``tnd`` (soft-string
torque and drag, buckling, broomstick), ``static`` (FE stiff-string equilibrium with contact)
and ``modal`` (natural frequencies, Campbell diagram, critical speeds), each into its own
sub-folder of ``--out``. ``--transient S`` adds a short time-domain run of S simulated seconds
(``drillstring run``, into ``--out``/transient/); ``--results FILE`` includes a run made before.
``--log LOG`` draws a rig log's samples on the broomstick charts. ``--html`` writes ``report.html``: one self-contained page with interactive figures of all of
it, the case summary and every warning (:mod:`drillstring.report`).
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from ..case import load_case
from ..display_units import resolve_system
from ..errors import CaseError
from ._common import console
from ._files import case_folder

STAGES = ("well", "tnd", "static", "modal")


def register(app: typer.Typer) -> None:
    """Add ``report``; it runs the other registered commands through ``app`` itself."""

    @app.command("report")
    def report(case_file: Path = typer.Argument(..., help="Case file (TOML)."),
               out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output folder (default out/<case-name>)."),
               skip: str = typer.Option("", help="Comma-separated stages to skip (well, tnd, static, modal)."),
               html: bool = typer.Option(False, "--html", help="Also write report.html: one self-contained page "
                                                               "with interactive figures and every warning."),
               units: Optional[str] = typer.Option(None, "--units", help="Display units: si or field (ft, in, klbf, "
                                                                         "ft·lbf, ppg, °/100 ft); default: the case's "
                                                                         "display_units."),
               transient: Optional[float] = typer.Option(None, "--transient", help="Also run a transient of this many "
                                                                                  "simulated seconds (FE cases)."),
               results: Optional[Path] = typer.Option(None, "--results", help="Include this transient results file "
                                                                             "(netCDF of `drillstring run`)."),
               log: Optional[Path] = typer.Option(None, "--log", help="A rig log (CSV with units, LAS): its samples "
                                                                      "on the broomstick charts (tnd and HTML)."),
               ) -> None:
        """Validate CASE and run well, tnd, static and modal into one output folder (and an HTML report)."""
        case = load_case(case_file)
        system = resolve_system(units, case)
        out = out or Path("out") / case_folder(case)     # out/<case-name>/, as every stage
        skipped = {s.strip() for s in skip.split(",") if s.strip()}
        unknown = skipped - set(STAGES)
        if unknown:
            raise CaseError("--skip", ",".join(sorted(unknown)), f"stages are {', '.join(STAGES)}")
        if transient is not None and not transient > 0:
            raise CaseError("--transient", transient, "> 0 simulated seconds")
        if transient is not None and results is not None:
            raise CaseError("--results", str(results), "give either --transient (run now) or --results (a run made before)")
        from ..report import capture_warnings, html_report, open_results
        if results is not None:
            path = results
            results = open_results(path)      # refused now, not after the stages
            if "time" not in results.variables:
                raise CaseError("--results", str(path), "is not the results file of a transient run (no time series)")
        if transient is not None and case.model != "fem":
            raise CaseError("--transient", transient, f"the report's transient is the FE run (model = 'fem'); this "
                                                      f"case has model = '{case.model}' (use drillstring run)")
        stages = [s for s in STAGES if s not in skipped]
        steps = ["check"] + stages + (["transient"] if transient is not None else []) + (["html"] if html else [])

        with capture_warnings() as caught, \
                Progress(TextColumn("[bold]report[/] {task.completed}/{task.total}: {task.fields[step]}"), BarColumn(),
                         TimeElapsedColumn(), console=console, transient=False) as bar:
            task = bar.add_task("report", total=len(steps), step="check")

            def advance(step: str) -> None:
                bar.update(task, step=step)

            app(["check", str(case_file)] + (["--units", system] if _has_units_option(app, "check") else []),
                standalone_mode=False)
            bar.advance(task)
            for stage in stages:
                advance(stage)
                console.rule(f"[bold]{stage}")
                args = [stage, str(case_file), "--out", str(out / stage)]
                if _has_units_option(app, stage):
                    args += ["--units", system]
                if stage == "tnd" and log is not None:
                    args += ["--log", str(log)]
                app(args, standalone_mode=False)
                bar.advance(task)
            if transient is not None:
                advance(f"transient ({transient:g} s simulated)")
                console.rule("[bold]transient")
                results = out / "transient" / "transient.nc"
                app(["run", str(case_file), "--out", str(results), "--duration", f"{transient:g}"],
                    standalone_mode=False)
                bar.advance(task)
            if html:
                advance("html")
                static = modal = None
                if "static" in stages:
                    from ..fem.results import StaticResult
                    static = StaticResult.load(out / "static" / "static.nc")
                if "modal" in stages:
                    from ..fem.results import ModalResult
                    modal = ModalResult.load(out / "modal" / "modal.nc")
                measured = None
                if log is not None:
                    from ..field import check_depths, classify, read_log
                    from ..field.figures import measured_points
                    lg = read_log(log)
                    check_depths(lg, case.td)
                    measured = measured_points(classify(lg), lg)
                page = html_report(case, out / "report.html", units=system, static=static, modal=modal,
                                   transient=results, warnings=caught, measured=measured,
                                   progress=lambda s: advance(f"html: {s}"))
                bar.advance(task)
        if html:
            console.print(f"[green]HTML report: {page}[/]")
        console.print(f"[green]report written to {out}/[/]")


def _has_units_option(app: typer.Typer, name: str) -> bool:
    """Whether the sub-command ``name`` takes ``--units`` (every one should; a command that does
    not yet is run without it rather than refused)."""
    import inspect

    from ..cli import load_command_module
    load_command_module(name)      # commands are registered when first used (drillstring.cli)
    for cmd in app.registered_commands:
        if (cmd.name or cmd.callback.__name__) == name:
            return "units" in inspect.signature(cmd.callback).parameters
    return False
