"""``drillstring run CASE``: a transient simulation, written to a netCDF file while it runs.

Dispatches on ``case.model``: ``"fem"`` → :func:`drillstring.transient.run_transient` (whole
string, with a progress bar: simulated time, real-time factor, Newton iterations per step;
``--resume`` continues from the checkpoint next to ``--out``); ``"lumped"`` → the lumped 8-DOF
model of seed 001 (``[lumped]`` table); ``"torsion"`` → the torsional stick-slip model
(``[torsion]`` table, :func:`drillstring.torsion.run_case`).
"""
from __future__ import annotations

import math
from pathlib import Path

import typer
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from ..case import load_case
from ..errors import CaseError
from ..output_guard import check_overwritable, lock_output
from ._common import console


def _default_out(case_file: Path) -> Path:
    return Path("out") / Path(case_file).resolve().parent.name / f"{Path(case_file).stem}_transient.nc"


def _run_fem(case, out: Path, resume: bool, duration: float | None) -> Path:
    from ..transient import prepare, run_transient
    with console.status("preparing: mesh, static equilibrium, transient model (the first run after an "
                        "install also compiles the numerical kernels, about 30 s)"):
        if case.riser is not None:    # the string inside the moving riser (seed 003): riser coupled in
            from ..riser.coupled import prepare_coupled
            prep, observers = prepare_coupled(case, duration=duration)
        else:
            prep, observers = prepare(case, duration=duration), []
    with Progress(TextColumn("[bold]t = {task.fields[t]:.3f} s"), BarColumn(),
                  TextColumn("{task.percentage:>5.1f} %  {task.fields[rtf]:.2f}× real time  "
                             "{task.fields[newton]:.2f} Newton/step  {task.fields[rej]} rejected"),
                  TimeElapsedColumn(), console=console, transient=False) as bar:
        task = bar.add_task("run", total=1.0, t=0.0, rtf=0.0, newton=0.0, rej=0)

        def progress(info):
            bar.update(task, completed=info["t"] / info["t_end"], t=info["t"], rtf=info["rtf"],
                       newton=info["newton_per_step"], rej=info["rejected"])

        path = run_transient(case, out, resume=resume, progress=progress, prepared=prep, observers=observers)
    return path


def _run_lumped(case, out: Path, duration: float | None) -> Path:
    from ..lumped import run_lumped, save
    from ..lumped.from_case import lumped_from_case
    params = lumped_from_case(case)  # WOB, rpm, depth, inclination, hole, mud from the case
    t_end = 20.0 if duration is None else duration
    with console.status(f"lumped model: {t_end:g} s simulated"):
        ds = run_lumped(params, t_end=t_end)
    ds.attrs["case_name"] = case.name   # figures and reports name the case
    return save(ds, out)


def _run_torsion(case, out: Path, duration: float | None) -> Path:
    from ..torsion import run_case
    with console.status("torsional model"):
        return run_case(case, out, duration=duration)


def run(case_file: Path = typer.Argument(..., help="Case file (TOML)."),
        out: Path = typer.Option(None, "--out", "-o", help="Results file (netCDF); default out/<case>/<name>_transient.nc."),
        resume: bool = typer.Option(False, "--resume", help="Continue from the checkpoint next to --out."),
        duration: float = typer.Option(None, "--duration", help="Simulated time (s), overrides simulation.duration."),
        ) -> None:
    """Transient simulation of CASE; results written while the run goes."""
    from ..transient.output import commit_file
    case = load_case(case_file)
    out = _default_out(case_file) if out is None else out
    if resume and case.model != "fem":
        raise CaseError("--resume", True, f"only FE runs (model = 'fem') resume; this case has model = '{case.model}'")
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        raise CaseError("--duration", duration, "a finite time > 0 s")
    if Path(out).resolve() == Path(case_file).resolve():
        raise CaseError("--out", str(out), "is the case file itself; choose another results file")
    check_overwritable(out)                 # never replace a file that is not a results file of ours
    with lock_output(out):                  # one writer per output, before anything touches it
        if case.model == "fem":
            path = _run_fem(case, out, resume, duration)
        else:   # one file written at the end: to a temporary name, fsynced, renamed (never half a file)
            tmp = Path(out).with_name(Path(out).name + ".tmp")
            tmp.parent.mkdir(parents=True, exist_ok=True)
            (_run_lumped if case.model == "lumped" else _run_torsion)(case, tmp, duration)
            path = commit_file(tmp, Path(out))
    console.print(f"wrote {path}")


def register(app: typer.Typer) -> None:
    """Add the ``run`` command to the CLI."""
    app.command("run")(run)
