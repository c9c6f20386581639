"""``drillstring calibrate CASE LOG``: friction factors per hole section from a rig log.

Reads the log (CSV with units in the header, LAS 2.0 or WITSML 1.4.1 log XML), labels every sample by the operation
(rules printed with ``--show-rules``, changed with ``--rule NAME=VALUE``), drops slips,
connections and accelerations, fits one friction factor per group of ``--sections`` to the
pick-up and slack-off hook loads and the rotating off-bottom torque, and writes into ``--out``
(default ``out/<case>/calibrate/``): ``calibration.csv`` (factors, standard errors, 95 %
intervals; headers ``name_unit`` as every table of the package, docs/outputs.md), ``residuals.csv`` (every sample used), ``residuals_by_depth.csv`` (mean residual per
depth bin and where it departs from the model), ``classified.csv`` (each sample's load case and
why it was dropped), ``calibration.png`` (measured points on the model's curves) and
``calibrated_case.toml`` (the case with the fitted factors). ``--units field`` writes the tables
and draws the figure in ft, klbf and ft·lbf (``md_ft``, ``hook_load_measured_klbf``; friction
factors are dimensionless); ``--loss soft_l1|huber`` fits robustly (a tight spot does not pull
the factors; :mod:`drillstring.field.calibrate`).
"""
from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from ._common import console, print_table


def calibrate(case_file: Path = typer.Argument(..., help="Case file (TOML) of the well the log was measured in."),
              log_file: Path = typer.Argument(..., metavar="LOG", help="Rig log: CSV with units in the header "
                                                                       "(e.g. 'hook_load [kN]'), LAS 2.0 or "
                                                                       "WITSML 1.4.1 log XML."),
              sections: str = typer.Option("cased,open", help="Groups of hole sections with one friction factor "
                                                              "each: cased, open, all, hole.N or a section name."),
              out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output folder (default "
                                                                           "out/<case>/calibrate)."),
              families: str = typer.Option("pick_up,slack_off,rotating_off_bottom",
                                           help="Load cases fitted (also back_reaming)."),
              loss: str = typer.Option("linear", "--loss", help="linear (least squares), soft_l1 or huber (robust: "
                                                                "samples many noise levels off, a tight spot, weigh "
                                                                "less)."),
              units: Optional[str] = typer.Option(None, "--units", help="Table and figure units: si or field "
                                                                        "(default: the case's display_units)."),
              by_family: bool = typer.Option(False, "--by-family", help="Separate factors for tripping and for "
                                                                        "rotating in every group."),
              rule: List[str] = typer.Option([], "--rule", help="Change a classification rule, e.g. "
                                                                "--rule slips_hook_load=20klbf (see --show-rules)."),
              show_rules: bool = typer.Option(False, "--show-rules", help="Print the classification rules."),
              spacing: float = typer.Option(5.0, help="Station spacing of the soft-string model (m)."),
              grid_step: float = typer.Option(30.0, help="Bit-depth grid of the model (m); samples are "
                                                         "interpolated between its depths."),
              bootstrap: int = typer.Option(0, help="Also a moving-block bootstrap with this many refits."),
              write_case: bool = typer.Option(True, help="Write calibrated_case.toml with the fitted factors."),
              ) -> None:
    """Fit friction factors per hole section to the measured hook loads and torques of LOG."""
    from ..case import load_case
    from ..display_units import display_units
    from ..errors import CaseError
    from ..field import Rules, calibrate as fit, check_depths, classify, read_log, resolve_sections
    from ..field.calibrate import bootstrap as run_bootstrap
    from ..field.figures import plot_calibration
    from ..field.writeback import write_case as write_back
    from ._files import claim, default_out, write_csv

    case = load_case(case_file)
    u = display_units(units, case)
    changes = {}
    for item in rule:
        if "=" not in item:
            raise CaseError("--rule", item, "NAME=VALUE, e.g. slips_hook_load=20klbf")
        key, value = item.split("=", 1)
        changes[key.strip()] = value.strip()
    rules = Rules.from_mapping(changes, where="--rule")
    fams = tuple(f.strip() for f in families.split(",") if f.strip())
    if show_rules:
        print_table("classification rules (--rule NAME=VALUE)", [{"rule": n, "value": v, "decides": d}
                                                                  for n, v, d in rules.describe()])
    resolve_sections(case, sections)                 # a bad --sections before the log is read
    lg = read_log(log_file)
    check_depths(lg, case.td)
    cls = classify(lg, rules, fitted=fams)
    console.print(f"log {log_file.name}: {lg.n} samples; by operation (kept / all): " + ", ".join(
        f"{k} {v[1]}/{v[0]}" for k, v in cls.counts().items()))
    cal = fit(case, lg, sections=sections, families=fams, by_family=by_family, spacing=spacing,
              grid_step=grid_step, classification=cls, loss=loss)
    if bootstrap:
        run_bootstrap(case, cal, n=bootstrap)
    rows = cal.summary_rows()
    print_table(f"{case.name}: friction factors{'' if loss == 'linear' else f' ({loss} loss)'} fitted to {log_file.name} ({sum(v[1] for v in cls.counts().values())} "
                f"samples, {cal.elapsed_s:.2f} s, {cal.n_evaluations} model evaluations)",
                [{k: v for k, v in r.items() if k != "sections"} for r in rows], floatfmt="{:.4f}")
    for (fam, ch), sig in cal.sigma.items():
        q = "force" if ch == "hook_load" else "torque"
        console.print(f"  {fam} {ch}: residual {u(sig, q):.3g} {u.unit(q)} {'RMS' if loss == 'linear' else '(robust scale)'}, correlation time "
                      f"{cal.decay.get((fam, ch), 0.0):.3g} s")
    departs = [r for r in cal.depth_bins() if r["departure"]]
    for text in cal.diagnostics:
        console.print(f"[yellow]note:[/] {text}")
    if departs:
        console.print(f"[yellow]departures from the model[/] in {len(departs)} depth bins (residuals_by_depth.csv), "
                      "e.g. " + "; ".join(f"{r['load_case']} {u(r['depth_top_m'], 'depth'):.0f}–"
                                          f"{u(r['depth_bottom_m'], 'depth'):.0f} {u.unit('depth')}: "
                                          f"{_signed(u, r)}" for r in departs[:3]))
    if out is None:
        out = default_out(case, "calibrate")
    else:
        claim(out, case)
    # tables in SI (name_unit headers), then in the display units (md_ft, hook_load_measured_klbf)
    written = [u.convert_csv(write_csv(out / "calibration.csv", rows)),
               u.convert_csv(write_csv(out / "residuals.csv", cal.residual_rows())),
               u.convert_csv(write_csv(out / "residuals_by_depth.csv", _bins_si(cal.depth_bins()))),
               u.convert_csv(write_csv(out / "classified.csv", _classified_rows(lg, cls)))]
    fig = plot_calibration(cal, title=f"{case.name}: friction calibration on {log_file.name}", units=u)
    fig.savefig(out / "calibration.png", dpi=120)
    written.append(out / "calibration.png")
    if write_case:
        frictions = {k: p.value for p in cal.parameters if p.determined and not p.name.endswith(".rotating")
                     for k in p.group.file_index}
        if by_family:
            console.print("--by-family: the case file gets the tripping factors (one friction per section)")
        written.append(write_back(case_file, out / "calibrated_case.toml", frictions,
                                  note=f"calibrated on {log_file.name}"))
    console.print("wrote " + ", ".join(str(p) for p in written))


def _signed(u, r) -> str:
    """A bin's mean residual with its unit in the display units (``+25.1 kN``)."""
    q = "force" if r["channel"] == "hook_load" else "torque"
    return f"{u(r['mean_residual'], q):+.1f} {u.unit(q)}"


def _bins_si(rows):
    """Depth bins with the residual's unit in the headers (``name_unit``; docs/outputs.md)."""
    out = []
    for r in rows:
        row = {k: r[k] for k in ("load_case", "channel", "depth_top_m", "depth_bottom_m", "samples")}
        for c, tok in (("hook_load", "N"), ("surface_torque", "N_m")):
            on = r["channel"] == c
            row[f"mean_residual_{tok}"] = r["mean_residual"] if on else float("nan")
            row[f"std_error_{tok}"] = r["std_error"] if on else float("nan")
        row["departure"] = r["departure"]
        out.append(row)
    return out


def _classified_rows(lg, cls):
    names = cls.names()
    t = lg.time
    return [{"sample": k, "time_s": float(t[k]) if t is not None else "", "bit_depth_m": float(lg.bit_depth[k]),
             "load_case": names[k], "kept": int(cls.keep[k]), "dropped_because": cls.reason[k]}
            for k in range(lg.n)]


def register(app: typer.Typer) -> None:
    """Add the ``calibrate`` command to the CLI."""
    app.command("calibrate")(calibrate)
