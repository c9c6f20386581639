"""``drillstring map SWEEP_DIR``: operating-window maps of a finished (or partly finished) sweep.

Reads the sweep's records (so it also works on a sweep that was interrupted), draws a heatmap
per metric over the two swept fields (``map_<metric>.png``) and the combined safe window
(``safe_window.png``) for the limits: the defaults of :mod:`drillstring.sweep.maps`, then the
base case's ``[sweep] limits`` table, then ``--limit`` (a later limit on the same metric
replaces an earlier one). Writes ``safe_window.csv`` (one row per case, each limit's verdict).
"""
from __future__ import annotations

import csv
from pathlib import Path
from typing import List, Optional

import numpy as np
import typer

from ..errors import CaseError
from ._common import console

# the sweep package (xarray, pandas, matplotlib) is imported inside the functions: `map --help`
# and the rest of the CLI do not pay for it


def _select(ds, at: list[str]):
    from ..sweep.dataset import display_values
    for spec in at:
        if "=" not in spec:
            raise CaseError("--at", spec, "FIELD=VALUE in the field's display unit, e.g. operation.wob=8")
        field, value = (s.strip() for s in spec.split("=", 1))
        if field not in ds["status"].dims:
            raise CaseError("--at", field, f"one of the swept fields {', '.join(ds['status'].dims)}")
        try:
            v = float(value)
        except ValueError:
            raise CaseError("--at", spec, "VALUE is a number in the field's display unit") from None
        vals = display_values(ds, field)
        k = int(np.argmin(np.abs(vals - v)))
        if not np.isclose(vals[k], v, rtol=1e-6, atol=1e-12):
            raise CaseError("--at", spec, f"one of the swept values {', '.join(f'{x:g}' for x in vals)}")
        ds = ds.isel({field: k})
    return ds


def map_(sweep_dir: Path = typer.Argument(..., help="Sweep directory (the -o of drillstring sweep)."),
         limit: List[str] = typer.Option([], "--limit", help="METRIC<=VALUE or METRIC>=VALUE, e.g. "
                                         "stick_slip_severity<=0.5, impact_force_max_N<=20kN (repeatable)."),
         at: List[str] = typer.Option([], "--at", help="FIELD=VALUE: fix a third swept field (display unit)."),
         metric: List[str] = typer.Option([], "--metric", help="Draw only these metrics (repeatable; default: "
                                          "every metric that varies over the sweep)."),
         out: Optional[Path] = typer.Option(None, "--out", "-o", help="Folder for the figures; default SWEEP_DIR/maps."),
         units: Optional[str] = typer.Option(None, "--units", help="Colour-bar units: si or field (default: the "
                                             "base case's display_units)."),
         ) -> None:
    """Heatmaps of each metric over the two swept fields, and the combined safe window."""
    from ..sweep.dataset import display_values, gather
    from ..sweep.maps import case_limits, default_limits, parse_limit, plot_maps, safe_window
    if not Path(sweep_dir).is_dir():
        raise CaseError("SWEEP_DIR", str(sweep_dir), "is not a folder (give the -o of drillstring sweep)")
    ds = _select(gather(sweep_dir), at)
    metric_names = [k for k in ds.data_vars if k not in ("status", "error", "case_hash", "result_file", "attempts",
                                                          "wall_time_s")]
    limits = {lim.metric: lim for lim in default_limits(metric_names)}
    limits.update({lim.metric: lim for lim in case_limits(ds)})
    limits.update({lim.metric: lim for lim in (parse_limit(t, metric_names) for t in limit)})
    lims = list(limits.values())
    out = Path(sweep_dir) / "maps" if out is None else out
    for m in metric:
        if m not in metric_names:
            raise CaseError("--metric", m, f"one of {', '.join(metric_names)}")
    import json
    from types import SimpleNamespace

    from ..display_units import display_units
    try:
        default = json.loads(ds.attrs.get("base_case_json", "{}") or "{}").get("display_units")
    except (TypeError, ValueError):
        default = None
    u = display_units(units, SimpleNamespace(display_units=default))
    paths = plot_maps(ds, out, lims, metrics=list(metric) or None, units=u)
    inside, per = safe_window(ds, lims)
    flat_dims = list(ds["status"].dims)
    rows = []
    for idx in np.ndindex(*inside.shape):
        row = {f"{d}_{ds[d].attrs.get('display_unit', '')}".rstrip("_"): f"{display_values(ds, d)[i]:.10g}"
               for d, i in zip(flat_dims, idx)}
        row["status"] = str(ds["status"].values[idx])
        for lab, ok in per.items():
            row[lab] = "ok" if ok[idx] else "breaks"
        row["safe"] = "yes" if inside[idx] else "no"
        rows.append(row)
    csv_path = out / "safe_window.csv"
    with csv_path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    n_safe = int(inside.sum())
    console.print(f"{ds.attrs.get('case_name', '')}: {n_safe} of {inside.size} cases inside the safe window"
                  f" ({'; '.join(lim.label for lim in lims) or 'no limits'})")
    console.print("wrote " + ", ".join(str(p) for p in paths + [csv_path]))


def register(app: typer.Typer) -> None:
    """Add the ``map`` command to the CLI."""
    app.command("map")(map_)
