"""``drillstring compare RESULT MEASURED.csv``: measured downhole accelerations against the
simulated ones at the nearest monitor node (seed 002 §3.3, Figs. 8–9).

MEASURED.csv: time and accelerations with units in the header (``time_s, radial_g,
tangential_g`` or ``time [s], radial [g], tangential [g]``; :mod:`drillstring.post.compare`). Each measured column is matched by name
(radial/lateral, tangential, axial) to the monitor's ``acc_lateral_g``, ``acc_tangential_g``,
``acc_axial_g``; both are resampled onto one clock, band-passed with the tool's filter
(``--highpass``, ``--lowpass``, Hz) and compared: Pearson r (at zero lag and the best within
``--max-lag``), RMS, Welch spectra. Writes ``compare.csv`` and ``compare.png`` into ``-o DIR``.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import typer

from ..errors import CaseError
from ._common import console, print_table


def compare_cmd(result: Path = typer.Argument(..., help="Results file of `drillstring run` (FE transient)."),
                measured: Path = typer.Argument(..., help="Measured CSV: time and accelerations, units in the header."),
                md: float = typer.Option(None, "--md", help="MD (m) of the measuring tool: the nearest monitor node "
                                         "(default: the deepest monitor)."),
                time_offset: float = typer.Option(0.0, "--time-offset", help="Added to the measured clock (s)."),
                highpass: float = typer.Option(None, "--highpass", help="High-pass corner of the tool's filter (Hz)."),
                lowpass: float = typer.Option(None, "--lowpass", help="Low-pass corner of the tool's filter (Hz)."),
                max_lag: float = typer.Option(0.5, "--max-lag", help="Largest clock offset searched (s)."),
                out: Path = typer.Option(None, "--out", "-o", help="Output folder; default: beside RESULT."),
                ) -> None:
    """Pearson correlation, RMS and spectra of measured against simulated accelerations."""
    from ..plots.style import plt, save
    from ..post.compare import G, compare, read_measured, simulated_variable
    from ..transient.output import open_results

    if not (Path(result).exists() or Path(str(result) + ".store").exists()):
        raise CaseError("RESULT", str(result), "no such results file")
    try:
        ds = open_results(result)
    except (OSError, ValueError) as exc:
        raise CaseError("RESULT", str(result), f"a results file of `drillstring run` ({exc})") from None
    if "monitor_md" not in ds.variables or "acc_lateral_g" not in ds.variables:
        raise CaseError("RESULT", str(result), "a transient FE results file (monitor accelerations)")
    meas = read_measured(measured)
    mons = np.asarray(ds["monitor_md"].values, float)
    j = int(np.argmax(mons)) if md is None else int(np.argmin(np.abs(mons - md)))
    if md is not None and abs(mons[j] - md) > 50.0:
        raise CaseError("--md", md, f"within 50 m of a monitor node (monitors at {', '.join(f'{m:g}' for m in mons)} m)")
    t_sim = np.asarray(ds["time"].values, float)
    out = Path(result).with_suffix("") if out is None else Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows, res = [], {}
    for name, y in meas.channels.items():
        var = simulated_variable(name)
        r = compare(t_sim, np.asarray(ds[var].values[:, j], float) * G, meas.t + time_offset, y,
                    highpass=highpass, lowpass=lowpass, max_lag=max_lag)
        res[name] = r
        rows.append({"channel": name, "simulated": var, "monitor_md_m": float(mons[j]), "samples": r["n"],
                     "fs_Hz": r["fs"], "pearson_r": r["r"], "best_r": r["r_best"], "best_lag_s": r["lag_s"],
                     "rms_simulated_g": r["rms_sim"] / G, "rms_measured_g": r["rms_meas"] / G,
                     "rms_difference_g": r["rms_diff"] / G})
    from ..cf import write_rows   # name_unit headers, floats to 6 significant digits
    write_rows(out / "compare.csv", list(rows[0]), ([r[k] for k in rows[0]] for r in rows))
    fig, axes = plt.subplots(len(res), 2, figsize=(11, 3.2 * len(res)), squeeze=False)
    for (name, r), (a1, a2) in zip(res.items(), axes):
        a1.plot(r["t"], r["meas"] / G, lw=0.7, color="0.3", label="measured")
        a1.plot(r["t"], r["sim"] / G, lw=0.9, color="tab:blue", label="simulated")
        a1.set_xlabel("time (s)")
        a1.set_ylabel(f"{name} acceleration (g)")
        a1.set_title(f"{name}: Pearson r = {r['r']:.3f} (best {r['r_best']:.3f} at {r['lag_s'] * 1e3:.0f} ms)",
                     fontsize=9)
        a1.legend(fontsize=8)
        a1.grid(alpha=0.3)
        a2.semilogy(r["f"], r["psd_meas"] / G ** 2, lw=0.8, color="0.3", label="measured")
        a2.semilogy(r["f"], r["psd_sim"] / G ** 2, lw=0.9, color="tab:blue", label="simulated")
        a2.set_xlabel("frequency (Hz)")
        a2.set_ylabel("PSD (g²/Hz, Welch)")
        a2.legend(fontsize=8)
        a2.grid(alpha=0.3)
    fig.tight_layout()
    png = save(fig, out / "compare.png")
    print_table(f"measured vs simulated at MD {mons[j]:g} m", [
        {k: v for k, v in r.items() if k in ("channel", "pearson_r", "best_r", "best_lag_s", "rms_simulated_g",
                                             "rms_measured_g")} for r in rows], floatfmt="{:.4g}")
    console.print(f"wrote {out / 'compare.csv'}, {png}")
    (out / "compare.json").write_text(json.dumps(rows, indent=1))


def register(app: typer.Typer) -> None:
    """Add the ``compare`` command to the CLI."""
    app.command("compare")(compare_cmd)
