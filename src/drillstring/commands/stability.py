"""``drillstring stability CASE``: where the wellbore fails under the string's collisions (seed 002).

Runs the transient of CASE (its ``[simulation]`` table; ``--duration`` overrides the simulated
time) or reads an existing results file (``--from RESULT``), and writes to ``-o DIR``:
``stability.csv`` (per node: MD, distance from the bit, component, largest collision force,
collisions, collisions per metre, contact area, damaging force, instability coefficient, and
the quantities behind them), ``dangerous_intervals.csv`` (the intervals with n ≥ 1),
``stability_collisions.png`` and ``stability_instability.png``. Rock properties come from the
hole sections' ``[hole.rock]`` tables of CASE.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import typer

from ..case import load_case
from ..errors import CaseError
from ..units import parse_quantity
from ._common import console, default_out, print_table

NEEDED = ("collision_count", "collisions_per_m", "collision_force_max", "collision_force_max_per_m",
          "collision_window", "node_md")


def _read_result(path: Path):
    from ..transient.output import open_results
    if not Path(path).exists() and not Path(str(path) + ".store").exists():
        raise CaseError("--from", str(path), "no such results file")
    try:
        ds = open_results(path)
    except (OSError, ValueError) as exc:
        raise CaseError("--from", str(path), f"a results file of `drillstring run` (cannot be read: {exc})") from None
    missing = [v for v in NEEDED if v not in ds.variables]
    if "case_json" not in ds.attrs or missing:
        raise CaseError("--from", str(path), "a transient FE results file of `drillstring run` with collision "
                        f"statistics (missing: {', '.join(missing) or 'case_json'})")
    return ds


def _stats(ds) -> tuple[dict, float, np.ndarray]:
    stats = {k: np.asarray(ds[k].values, float) for k in NEEDED[:4]}
    return stats, float(ds["collision_window"].values), np.asarray(ds["node_md"].values, float)


def _write_table(path: Path, table: dict) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(table)
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for i in range(len(table[names[0]])):
            w.writerow([_fmt(table[k][i]) for k in names])
    return path


def _fmt(v):
    if isinstance(v, (str, np.str_)):
        return str(v)
    return f"{float(v):.6g}"


def stability(case_file: Path = typer.Argument(..., help="Case file (TOML) whose hole sections carry a rock table (hole.rock)."),
              duration: float = typer.Option(None, "--duration", help="Simulated time (s) of the transient run."),
              from_result: Path = typer.Option(None, "--from", help="Post-process this results file instead of running."),
              out: Path = typer.Option(None, "--out", "-o", help="Output folder; default out/<case>/stability."),
              rop: str = typer.Option(None, "--rop", help="Rate of penetration for the collision extrapolation "
                                      "of eqs. 13-16, e.g. '5 m/h' (default: none, the simulated count)."),
              units: str = typer.Option(None, "--units", help="Figure units: si or field (default: the case's "
                                        "display_units); stability.csv stays SI (its columns are a contract)."),
              ) -> None:
    """Collision statistics, damaging force and instability coefficient along the string (seed 002)."""
    from ..post.stability import stability as analyse
    from ..post.stability_plot import collision_figure, instability_figure
    from ..transient.build import mesh_of

    case = load_case(case_file)
    from ..display_units import display_units
    u = display_units(units, case)
    if case.model != "fem":
        raise CaseError("model", case.model, "'fem' (the stability analysis post-processes the FE transient)")
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        raise CaseError("--duration", duration, "a finite time > 0 s")
    if from_result is not None and duration is not None:
        raise CaseError("--duration", duration, "not with --from (the results file's window is used)")
    v_rop = None if rop is None else parse_quantity(rop, "velocity", "--rop")
    out = default_out(case_file, "stability") if out is None else Path(out)
    mesh = mesh_of(case)
    # refuse a case without rock before a long run
    from ..post.stability import rock_at_nodes
    rock_at_nodes(case, mesh)
    if from_result is None:
        from ..output_guard import check_overwritable, lock_output
        from .run import _run_fem
        res = out / "stability_transient.nc"
        check_overwritable(res)
        with lock_output(res):
            _run_fem(case, res, False, duration)
        from_result = res
    ds = _read_result(from_result)
    stats, window, node_md = _stats(ds)
    if node_md.size != mesh.n_nodes or np.abs(node_md - mesh.node_md).max() > 1e-6:
        raise CaseError("--from", str(from_result), f"a run of this case's mesh ({mesh.n_nodes} nodes; the file "
                        f"has {node_md.size}): run `drillstring stability {case_file}` to simulate it")
    st = analyse(case, mesh, stats, window, v_rop)
    csv_path = _write_table(out / "stability.csv", st.table)
    rows = [{"from (m from bit)": r["from_distance_m"], "to (m from bit)": r["to_distance_m"],
             "MD top (m)": r["md_top_m"], "MD bottom (m)": r["md_bottom_m"],
             "max n": r["max_instability_coefficient"], "components": r["components"]} for r in st.intervals]
    iv_path = out / "dangerous_intervals.csv"     # name_unit headers like stability.csv (drillstring.cf)
    iv_cols = ("from_distance_m", "to_distance_m", "md_top_m", "md_bottom_m", "max_instability_coefficient",
               "components")
    _write_table(iv_path, {k: [r[k] for r in st.intervals] for k in iv_cols})
    figs = [collision_figure(st, out / "stability_collisions.png", f"{case.name}: collisions ({window:g} s simulated)",
                             units=u),
            instability_figure(st, out / "stability_instability.png", f"{case.name}: instability coefficient",
                               units=u)]
    t = st.table
    k = int(np.argmax(t["instability_coefficient"]))
    console.print(f"{int(t['collisions'].sum())} collisions in {window:g} s; largest collision force "
                  f"{t['max_collision_force_N'].max() / 1e3:.1f} kN; largest n = {t['instability_coefficient'][k]:.3f} "
                  f"at {t['distance_from_bit_m'][k]:.1f} m from the bit ({t['component'][k]})")
    if rows:
        print_table("intervals with n ≥ 1 (dangerous, Table 8)", rows)
    else:
        console.print("no interval with n ≥ 1: the wellbore is safe along the whole string (Table 8)")
    console.print("wrote " + ", ".join(str(p) for p in (csv_path, iv_path, *figs)))


def register(app: typer.Typer) -> None:
    """Add the ``stability`` command to the CLI."""
    app.command("stability")(stability)
