"""``drillstring steer CASE [--toolfaces N] [--transient [--duration S]] [-o DIR]``: steering force of a bent-housing motor BHA over one revolution (seed 004).

Solves the static FE with the bend at ``--toolfaces`` toolfaces over one revolution (rotating
friction at the case's rpm), or with ``--transient`` runs the FE transient (the case's
``[simulation]`` table, the housing and its bend turning with the string) for ``--duration``
and takes the bit side force sampled over its last whole revolutions (``steer_transient.nc``
keeps the run); and writes into ``--out``: ``steering.csv`` (one row per toolface:
the bit side force on the formation, its build and walk components, eq. 10), ``steering_summary.csv``
(eqs. 11–14: the resultant steering force and its direction, the mean build-up and drop-off
forces, the side-force range; with ``--build-tendency`` the equilibrium build rates sliding at
toolface 0 and rotating, and the three-point geometry, °/30 m) and ``steering_polar.png``.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import numpy as np
import typer

from ..case import load_case
from ..errors import CaseError
from ..operations import case_rpm, case_wob, rotating_rpm
from ..string.motor import motors_of
from ._common import console, default_out, print_table, write_csv


def steering_rows(forces):
    """Rows of ``steering.csv`` (SI with the unit in the column name); the face-only columns are
    empty (NaN) for a transient, whose observer records the whole bit."""
    face = forces.face if forces.face is not None else np.full((forces.build.size, 2), np.nan)
    return [{"toolface_deg": math.degrees(t), "side_force_N": float(f), "build_force_N": float(b),
             "walk_force_N": float(w), "force_direction_deg": math.degrees(d), "axial_force_N": float(a),
             "face_build_force_N": float(fb), "face_walk_force_N": float(fw)}
            for t, f, b, w, d, a, (fb, fw) in zip(forces.toolface, forces.side_force, forces.build, forces.walk,
                                                  forces.direction, forces.axial, face)]


def summary_row(case, s, n: int, source: str = "static FE") -> dict:
    """The one row of ``steering_summary.csv``."""
    traj = case.trajectory()
    inc = math.degrees(float(traj.at(np.array([case.bit_depth])).inc[0]))
    m = motors_of(case)
    return {"resultant_N": s.resultant, "direction_deg": math.degrees(s.direction),
            "build_mean_N": s.build_mean, "drop_mean_N": s.drop_mean,
            "build_resultant_N": s.build_resultant, "walk_resultant_N": s.walk_resultant,
            "side_force_min_N": s.side_min, "side_force_max_N": s.side_max, "side_force_mean_N": s.side_mean,
            "toolfaces": n, "wob_N": case_wob(case), "inclination_deg": inc,
            "bend_angle_deg": math.degrees(m[0].bend_angle) if m else 0.0,
            "string_rpm": rotating_rpm(case) * 30 / math.pi,
            "rotor_rpm": m[0].rotor_speed * 30 / math.pi if m else 0.0, "source": source}


def steer(case_file: Path = typer.Argument(..., help="Case file (TOML) with a bent-housing motor."),
          toolfaces: int = typer.Option(36, "--toolfaces", "-n", help="Toolfaces over one revolution."),
          out: Optional[Path] = typer.Option(None, "--out", "-o", help="Folder for the CSVs and the figure."),
          transient: bool = typer.Option(False, "--transient", help="From an FE transient over whole revolutions."),
          sliding: bool = typer.Option(False, "--sliding", help="Static sweep with the string sliding (friction "
                                                                 "along the hole): the side force at each toolface "
                                                                 "the housing may be held at."),
          duration: Optional[float] = typer.Option(None, help="Transient duration (s); default 3.5 revolutions."),
          build_tendency: bool = typer.Option(False, "--build-tendency",
                                              help="Add the equilibrium build rates (sliding at toolface 0, "
                                                   "rotating) and the three-point geometry to the summary."),
          units: Optional[str] = typer.Option(None, "--units", help="Figure units: si or field (default: the "
                                                                    "case's display_units); the CSVs stay SI."),
          ) -> None:
    """Bit side force over one revolution of the bend and the resultant steering force (seed 004 eqs. 10–14)."""
    from ..fem.build import FEOptions
    from ..post.steering import static_sweep, summarize
    from ..post.steering_plot import polar_figure
    case = load_case(case_file)
    from ..display_units import display_units
    u = display_units(units, case)
    out = default_out(case_file, "steer") if out is None else out
    if transient:
        forces, s, label = _transient(case, out, duration)
        toolfaces = forces.build.size
    else:
        forces = static_sweep(case, toolfaces, options=FEOptions(), sliding=sliding)
        s = summarize(forces)
        label = f"static FE, {toolfaces} toolfaces" + (", sliding" if sliding else "")
    row = summary_row(case, s, toolfaces, "transient FE" if transient else ("static FE, sliding" if sliding
                                                                             else "static FE"))
    if build_tendency:
        row.update(_build_tendency(case))
    print_table(f"{case.name}: bit side force over one revolution ({label})",
                [{"side force kN": f"{s.side_min / 1e3:.2f}–{s.side_max / 1e3:.2f}",
                  "mean kN": s.side_mean / 1e3, "build-up kN": s.build_mean / 1e3, "drop-off kN": s.drop_mean / 1e3,
                  "resultant kN": s.resultant / 1e3, "direction deg": row["direction_deg"]}])
    written = [write_csv(out / "steering.csv", steering_rows(forces)),
               write_csv(out / "steering_summary.csv", [row]),
               polar_figure(forces, s, out / "steering_polar.png", title=case.name,
                            what="samples over whole revolutions" if transient else "toolfaces", units=u)]
    console.print("wrote " + ", ".join(str(p) for p in written))


def _build_tendency(case) -> dict:
    """Equilibrium build rates (°/30 m, + builds) sliding at toolface 0 and rotating, and the three-point geometry."""
    from ..post.build_tendency import RAD_PER_M_TO_DEG_PER_30M as K, bent_bha_three_point, equilibrium_build_rate
    g = bent_bha_three_point(case)
    out = {"build_rate_sliding_deg_per_30m": equilibrium_build_rate(case, "sliding") * K,
           "build_rate_rotating_deg_per_30m": equilibrium_build_rate(case, "rotating", n=12) * K,
           "three_point_bit_bend_stabilizer_deg_per_30m": g["bit_bend_stabilizer"] * K}
    if "bit_two_stabilizers" in g:
        out["three_point_bit_two_stabilizers_deg_per_30m"] = g["bit_two_stabilizers"] * K
    print_table("build tendency (°/30 m, + builds)", [{k.replace("_deg_per_30m", "").replace("_", " "): v
                                                        for k, v in out.items()}])
    return out


def _transient(case, out: Path, duration):
    """Run the transient with the bit side-force observer; the samples of its last whole revolutions."""
    from ..post.steering_transient import BitSideForceObserver, summarize_run
    from ..transient.run import prepare, run_transient
    rpm = case_rpm(case)
    if duration is None:
        if not rpm > 0:
            raise CaseError("operation.rpm", rpm, "> 0 for a transient over whole revolutions (or give --duration)")
        duration = 3.5 * 2 * math.pi / rpm
    prep = prepare(case, duration=duration)
    out.mkdir(parents=True, exist_ok=True)
    path = run_transient(case, out / "steer_transient.nc", prepared=prep, observers=[BitSideForceObserver(prep)])
    forces, s, n_rev = summarize_run(path)
    return forces, s, f"transient FE, {n_rev} revolutions, {forces.build.size} samples"


def register(app: typer.Typer) -> None:
    """Add the ``steer`` command to the CLI."""
    app.command("steer")(steer)
