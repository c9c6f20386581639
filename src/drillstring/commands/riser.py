"""``drillstring riser CASE``: the marine riser of a case in the sea (seed 003 §2.1).

Builds the riser of the case's ``[riser]`` and ``[sea]`` tables on the string's beam element,
solves its static equilibrium (tension, weight, buoyancy, vessel offset, steady current and
wind), its lateral modes about it and its motion over ``riser.duration`` in the sea
(``[sea].loads``: the paper's F = A sin ωt or Morison with the relative velocity). Prints the
summary, writes into ``--out``: ``riser_profile.csv`` (along MD: static deflection, envelope,
bending stress, tension), ``riser_modes.csv``, ``riser_time.csv`` (top tension, joint angles,
displacement at quarter depths), ``riser_envelope.png``, ``riser_time.png``, ``riser_modes.png``;
with ``--run RESULT`` (a ``drillstring run`` of the case) also the coupled run's ``orbits.png``,
``impacts.png``, ``bit_speed.png`` and ``riser_motion.png``.
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np
import typer

from ..case import load_case
from ..errors import CaseError
from ._common import console, print_table
from ._files import claim, default_out, write_csv


def riser(case_file: Path = typer.Argument(..., help="Case file (TOML) with [riser] and [sea] tables."),
          out: Optional[Path] = typer.Option(None, "--out", "-o", help="Folder (default out/<case>/riser)."),
          duration: Optional[float] = typer.Option(None, help="Simulated time (s); default riser.duration."),
          dt: Optional[float] = typer.Option(None, help="Time step (s); default riser.time_step."),
          run: Optional[Path] = typer.Option(None, "--run", help="Results file of `drillstring run` on CASE (the "
                                                               "string in the moving riser): draw its figures too."),
          units: Optional[str] = typer.Option(None, "--units", help="Figure units: si or field (default: the "
                                                                    "case's display_units)."),
          ) -> None:
    """Static, modal and time response of the riser of CASE in its sea."""
    import xarray as xr
    from ..riser.analysis import riser_from_case, riser_static, riser_transient
    from ..riser.figures import coupled_figures, envelope_figure, modes_figure, time_figure
    from ..riser.model import mode_shapes
    case = load_case(case_file)
    from ..display_units import display_units
    u = display_units(units, case)
    if run is not None and not Path(run).is_file():
        raise CaseError("--run", str(run), "a results file of `drillstring run` on this case")
    r, sea_spec = riser_from_case(case)
    st = riser_static(r, sea_spec)
    freqs, shapes = mode_shapes(r, st.q_full, 6)
    summary = [{"length m": r.spec.length, "water depth m": r.sea.depth, "air gap m": r.air_gap,
                "top tension kN": r.top_tension / 1e3, "bottom tension kN": r.bottom_tension / 1e3,
                "loads": sea_spec.loads, "elements": r.n_nodes - 1}]
    term = r.model.extra_terms[0]
    if sea_spec.loads == "paper":
        summary[0]["A (eq. 5) kN"] = term.total / 1e3
    print_table(f"{case.name}: riser", summary, "{:.4g}")
    print_table("riser lateral modes (about the static state)",
                [{"mode": j + 1, "frequency Hz": float(f), "period s": float(1 / f)} for j, f in enumerate(freqs)],
                "{:.4f}")
    res = riser_transient(r, sea_spec, duration=duration, dt=dt)
    k = int(np.argmax(res.envelope))
    print_table("riser response", [{
        "max displacement m": float(res.envelope.max()), "at MD m": float(r.md[k]),
        "max bending stress MPa": float(res.stress_max.max() / 1e6),
        "max top angle deg": float(np.degrees(res.joint_angles[:, 0].max())),
        "max bottom angle deg": float(np.degrees(res.joint_angles[:, 1].max())),
        "top tension range kN": f"{res.top_tension.min() / 1e3:.1f}–{res.top_tension.max() / 1e3:.1f}",
        "real-time factor": res.real_time_factor}], "{:.4g}")
    if out is None:
        out = default_out(case, "riser")
    else:
        claim(out, case)
    tension = r.tension()
    tn = np.interp(r.md, 0.5 * (r.md[1:] + r.md[:-1]), tension)
    written = [write_csv(out / "riser_profile.csv", [
        {"md_m": float(r.md[i]), "elevation_m": float(r.z[i]),
         "static_north_m": float(res.static_displacement[i, 0]), "static_east_m": float(res.static_displacement[i, 1]),
         "envelope_m": float(res.envelope[i]), "static_stress_MPa": float(res.static_stress[i] / 1e6),
         "stress_max_MPa": float(res.stress_max[i] / 1e6), "tension_kN": float(tn[i] / 1e3)}
        for i in range(r.n_nodes)])]
    written.append(write_csv(out / "riser_modes.csv", [{"mode": j + 1, "frequency_Hz": float(f)}
                                                        for j, f in enumerate(freqs)]))
    picks = [int(np.argmin(np.abs(r.md - f * r.spec.length))) for f in (0.25, 0.5, 0.75)]
    rows = []
    for n, t in enumerate(res.t):
        row = {"time_s": float(t), "top_tension_kN": float(res.top_tension[n] / 1e3),
               "top_angle_deg": float(np.degrees(res.joint_angles[n, 0])),
               "bottom_angle_deg": float(np.degrees(res.joint_angles[n, 1]))}
        for k in picks:
            row[f"north_md{r.md[k]:.0f}_m"] = float(res.displacement[n, k, 0])
            row[f"east_md{r.md[k]:.0f}_m"] = float(res.displacement[n, k, 1])
        rows.append(row)
    written.append(write_csv(out / "riser_time.csv", rows))
    written.append(envelope_figure(res, tension, r.air_gap, out / "riser_envelope.png", case.name, units=u))
    written.append(time_figure(res, out / "riser_time.png", title=case.name, units=u))
    written.append(modes_figure(r.md, shapes, freqs, r.air_gap, out / "riser_modes.png", case.name, units=u))
    if run is not None:
        with xr.open_dataset(run) as ds:
            if "riser_north" not in ds:
                raise CaseError("--run", str(run), "a run of a case with a [riser] table (no riser variables in it)")
            written += coupled_figures(ds, out, case.name, units=u)
    console.print("wrote " + ", ".join(str(p) for p in written))


def register(app: typer.Typer) -> None:
    """Add the ``riser`` command to the CLI."""
    app.command("riser")(riser)
