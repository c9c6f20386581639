"""``drillstring sweep CASE --vary FIELD=SPEC ... --analysis NAME``: a parameter study on Dask.

Each ``--vary`` adds a swept field (a list ``operation.wob=4t,8t,12t`` or a range
``operation.rpm=40rpm:120rpm:5``); several give the full grid, ``--zip`` pairs them instead.
Every case runs in a worker of a local Dask cluster (one process per core, or ``--workers``) or
of the cluster at ``--scheduler``. Writes into ``-o`` one record and one full result file per
case (``cases/``), then ``summary.nc`` and ``summary.csv``; ``--resume`` keeps the cases already
done there and runs the rest. ``drillstring map DIR`` draws the operating-window maps.
"""
from __future__ import annotations

import importlib
import logging
import math
from pathlib import Path
from typing import List, Optional

import typer

from ..case import load_case
from ..errors import CaseError
from ._common import console, print_table

# the sweep package (xarray, pandas, dask: ~1 s) and rich.progress are imported inside the
# command, so `drillstring sweep --help` and the CLI's other commands do not pay for them

#: Metrics printed in the closing table (all are in summary.csv).
HEADLINE = {
    "tnd": ("hook_load_pick_up_N", "hook_load_slack_off_N", "surface_torque_rotary_drilling_N_m"),
    "static": ("hook_load_pick_up_N", "surface_torque_rotary_drilling_N_m", "contact_force_max_N"),
    "modal": ("frequency_1_Hz", "critical_speed_min_rpm", "critical_speed_margin"),
    "run": ("stick_slip_severity", "lateral_acc_max_g", "impact_force_max_N", "whirl_direction"),
    "steer": ("steering_resultant_N", "steering_direction_deg", "build_resultant_N"),
    "stability": ("instability_coefficient_max", "dangerous_nodes", "collision_force_max_N", "lateral_acc_max_g"),
}


def _options(analysis: str, **given) -> dict:
    from ..sweep import get_analysis
    allowed = get_analysis(analysis).options
    out = {}
    for k, v in given.items():
        if v is None:
            continue
        if k not in allowed:
            raise CaseError(f"--{k}", v, f"not an option of the {analysis} analysis "
                            f"(its options: {', '.join('--' + o for o in allowed) or 'none'})")
        out[k] = v
    return out


def sweep(case_file: Path = typer.Argument(..., help="Case file (TOML)."),
          vary: List[str] = typer.Option(..., "--vary", help="FIELD=SPEC: a list (operation.wob=4t,8t,12t) or a "
                                         "range START:STOP:N or START:STOP:STEP (operation.rpm=40rpm:120rpm:5)."),
          analysis: str = typer.Option(..., "--analysis", "-a", help="tnd, static, modal, run, stability or steer."),
          zip_: bool = typer.Option(False, "--zip", help="Pair the lists (equal lengths) instead of the full grid."),
          workers: Optional[int] = typer.Option(None, "--workers", help="Worker processes of the local cluster "
                                                "(default: one per core)."),
          scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Address of a running dask.distributed "
                                                  "scheduler (e.g. tcp://10.0.0.5:8786); its workers must see -o."),
          out: Optional[Path] = typer.Option(None, "--out", "-o", help="Sweep directory; default "
                                             "out/<case folder>/sweep_<analysis>."),
          resume: bool = typer.Option(False, "--resume", help="Keep the finished cases in -o, run the rest."),
          duration: Optional[float] = typer.Option(None, "--duration", help="run: simulated time per case (s)."),
          discard: Optional[float] = typer.Option(None, "--discard", help="run: fraction of the run dropped as "
                                                  "start-up from the time statistics (default 0.2)."),
          spacing: Optional[float] = typer.Option(None, "--spacing", help="tnd: station spacing (m)."),
          modes: Optional[int] = typer.Option(None, "--modes", help="modal: number of modes (default 10)."),
          toolfaces: Optional[int] = typer.Option(None, "--toolfaces", help="steer: toolfaces over one revolution "
                                                  "(default 12)."),
          rop: Optional[str] = typer.Option(None, "--rop", help="stability: rate of penetration for the collision "
                                            "extrapolation, e.g. '5 m/h'."),
          ) -> None:
    """Run ANALYSIS on every case of a grid of CASE's fields, in parallel; one summary Dataset."""
    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn,
                               TimeRemainingColumn)

    from ..sweep import analysis_names, get_analysis, run_sweep
    from ..sweep.execute import check_sweep_dir
    from ..sweep.grid import Grid
    if analysis not in analysis_names():
        raise CaseError("--analysis", analysis, f"one of {', '.join(analysis_names())}")
    if workers is not None and workers < 1:
        raise CaseError("--workers", workers, ">= 1")
    if workers is not None and scheduler:
        raise CaseError("--workers", workers, "the cluster at --scheduler has its own workers; give one of the two")
    get_analysis(analysis)   # a missing plugin is refused before any work
    if logging.getLogger().getEffectiveLevel() > logging.INFO:   # dask's own INFO chatter only with -v
        importlib.import_module("distributed")   # its import sets its loggers' levels: quieten them after it
        logging.getLogger("distributed").setLevel(logging.ERROR)
    case = load_case(case_file)
    options = _options(analysis, duration=duration, discard=discard, spacing=spacing, modes=modes,
                       toolfaces=toolfaces, rop=rop)
    grid = Grid.build(case, vary, zip=zip_)
    out = Path("out") / Path(case_file).resolve().parent.name / f"sweep_{analysis}" if out is None else out
    check_sweep_dir(out, resume)
    console.print(f"{case.name}: {len(grid)} case{'s' if len(grid) != 1 else ''} ({' × '.join(f'{len(a)} {a.label}' for a in grid.axes)}"
                  f"{', zipped' if zip_ else ''}), analysis {analysis}, into {out}")
    failed = [0]
    with Progress(TextColumn("[bold]cases"), BarColumn(), MofNCompleteColumn(),
                  TextColumn("{task.fields[failed]} failed"), TimeElapsedColumn(), TextColumn("ETA"),
                  TimeRemainingColumn(), console=console) as bar:
        task = bar.add_task("sweep", total=len(grid), failed=0)

        def progress(done, total, rec):
            if rec is not None and rec.get("status") != "ok":
                failed[0] += 1
            bar.update(task, completed=done, total=total, failed=failed[0])

        ds = run_sweep(case, grid, analysis, out=out, resume=resume, options=options, workers=workers,
                       scheduler=scheduler, progress=progress)
    _report(ds, analysis)
    console.print(f"wrote {out / 'summary.nc'}, {out / 'summary.csv'} and {ds.attrs['cases_ok']} result files in "
                  f"{out / 'cases'}; maps: drillstring map {out}")
    if ds.attrs["cases_failed"]:
        console.print(f"[bold red]{ds.attrs['cases_failed']} case(s) failed[/] (their errors are in summary.csv); "
                      f"after a fix, `--resume` reruns only them")


def _report(ds, analysis: str) -> None:
    fields = [k for k in ds.coords if "display_unit" in ds[k].attrs]
    heads = [m for m in HEADLINE.get(analysis, ()) if m in ds] or [k for k in ds.data_vars][:3]
    flat = ds.stack(_row=list(ds["status"].dims))
    rows = []
    for i in range(min(flat.sizes["_row"], 60)):
        row = {}
        for f in fields:
            unit = ds[f].attrs["display_unit"]
            row[f"{f} {unit}".strip()] = float(flat[f].values[i]) / float(ds[f].attrs["display_factor"] or 1.0)
        for m in heads:
            v = float(flat[m].values[i])
            row[m] = v if math.isfinite(v) else "nan"
        row["status"] = str(flat["status"].values[i])
        rows.append(row)
    print_table(f"{ds.attrs['case_name']}: {analysis} sweep ({ds.attrs['cases_ok']} ok, "
                f"{ds.attrs['cases_failed']} failed)", rows, "{:.4g}")


def register(app: typer.Typer) -> None:
    """Add the ``sweep`` command to the CLI."""
    app.command("sweep")(sweep)
