"""Gather a sweep directory's records into one :class:`xarray.Dataset` (and its tidy CSV).

Dimensions are the swept fields (a full grid) or one ``case`` dimension (a zipped grid, the
fields then coordinates along it). Coordinates are SI; each carries ``display_unit`` (the unit
the grid was given in) and ``display_factor`` (SI per display unit) for tables and figures.
Variables: one per metric of the analysis (``units``, ``long_name``), and per case ``status``
(``ok``, ``failed`` or ``missing`` while the sweep has not reached it), ``error``, ``attempts``,
``wall_time_s``, ``case_hash``, ``result_file`` (relative to the sweep directory).
"""
from __future__ import annotations

import csv
import io
import json
import math
import os
from pathlib import Path

import numpy as np
import xarray as xr

from ..errors import CaseError
from ..files import commit_file
from .analyses import get_analysis
from .grid import Grid
from .records import MANIFEST, atomic_write_bytes, load_record

__all__ = ["gather", "write_summary", "read_manifest", "display_values"]


def read_manifest(sweep_dir) -> dict:
    p = Path(sweep_dir) / MANIFEST
    try:
        return json.loads(p.read_text())
    except FileNotFoundError:
        raise CaseError("SWEEP_DIR", str(sweep_dir), f"is not a sweep directory (no {MANIFEST})") from None
    except ValueError as exc:
        raise CaseError("SWEEP_DIR", str(p), f"unreadable manifest ({exc})") from None


def _si_unit(unit: str, factor: float) -> str:
    """The SI unit of a display unit (via pint), for the coordinate's ``units`` attribute."""
    if not unit:
        return ""
    from ..units import ureg
    text = "tonne_force" if unit.strip() in ("t", "tf") else unit
    try:
        q = ureg.Quantity(1.0, text).to_base_units()
        return f"{q.units:~}".replace("rad", "rad").strip() or "1"
    except Exception:   # an unusual unit text: say how to get back to it
        return f"SI ({factor:g} per {unit})"


def gather(sweep_dir) -> xr.Dataset:
    """The Dataset of the records in ``sweep_dir`` (missing cases NaN with status 'missing')."""
    sweep_dir = Path(sweep_dir)
    man = read_manifest(sweep_dir)
    grid = Grid.from_dict(man["grid"])
    analysis = man["analysis"]
    try:
        metrics = get_analysis(analysis).metrics
    except CaseError:
        metrics = None   # a plugin not installed here: take the metric names from the records
    shape = grid.shape
    recs = {}
    for p in man["points"]:
        rec = load_record(sweep_dir, p["key"], p["case_hash"])
        recs[tuple(p["index"])] = (p, rec)
    if metrics is None:
        names = sorted({k for _, r in recs.values() if r for k in r.get("metrics", {})})
        metrics = {k: ("", k) for k in names}
    data = {k: np.full(shape, np.nan) for k in metrics}
    status = np.full(shape, "missing", dtype=object)
    error = np.full(shape, "", dtype=object)
    chash = np.full(shape, "", dtype=object)
    rfile = np.full(shape, "", dtype=object)
    attempts = np.zeros(shape, dtype=np.int64)
    wall = np.full(shape, np.nan)
    for idx, (p, rec) in recs.items():
        chash[idx] = p["case_hash"]
        if rec is None:
            continue
        status[idx] = rec.get("status", "failed")
        error[idx] = (f"{rec.get('error_type', '')}: {rec.get('error', '')}" if rec.get("status") != "ok" else "")
        rfile[idx] = rec.get("result_file", "")
        attempts[idx] = int(rec.get("attempt", 1))
        wall[idx] = float(rec.get("wall_time_s", math.nan))
        for k, v in rec.get("metrics", {}).items():
            if k in data:
                data[k][idx] = float(v)
    dims = grid.dims
    coords = {}
    for a in grid.axes:
        factor = (a.si[0] / a.display[0]) if a.display[0] not in (0, 0.0) else (
            next((s / d for s, d in zip(a.si, a.display) if d), 1.0))
        attrs = {"long_name": a.field, "units": _si_unit(a.unit, factor), "display_unit": a.unit,
                 "display_factor": float(factor)}
        coords[a.field] = (("case",) if grid.zip else (a.field,), np.asarray(a.si, float), attrs)
    if grid.zip:
        coords["case"] = ("case", np.arange(shape[0]))
    ds = xr.Dataset(coords=coords)
    for k, (unit, long_name) in metrics.items():
        ds[k] = (dims, data[k], {"units": unit, "long_name": long_name})
    ds["status"] = (dims, status.astype(str))
    ds["error"] = (dims, error.astype(str))
    ds["case_hash"] = (dims, chash.astype(str))
    ds["result_file"] = (dims, rfile.astype(str))
    ds["attempts"] = (dims, attempts)
    ds["wall_time_s"] = (dims, wall, {"units": "s", "long_name": "wall time of the case on its worker"})
    ds.attrs.update({"analysis": analysis, "options_json": json.dumps(man.get("options", {})),
                     "case_name": man.get("case_name", ""), "base_case_hash": man.get("case_hash", ""),
                     "base_case_json": json.dumps(man.get("case", {})), "zip": int(grid.zip),
                     "sweep_dir": str(sweep_dir), "drillstring_version": man.get("drillstring_version", ""),
                     "cases_ok": int(np.sum(status == "ok")), "cases_failed": int(np.sum(status == "failed")),
                     "cases_missing": int(np.sum(status == "missing"))})
    return ds


def display_values(ds: xr.Dataset, field: str) -> np.ndarray:
    """A swept coordinate in its display unit."""
    c = ds[field]
    return c.values / float(c.attrs.get("display_factor", 1.0) or 1.0)


def _column(field: str, unit: str) -> str:
    if not unit:
        return field
    safe = unit.replace(" ", "").replace("/", "_per_").replace("*", "_")
    return f"{field}_{safe}"


def write_summary(ds: xr.Dataset, sweep_dir) -> list[Path]:
    """``summary.nc`` (the Dataset) and ``summary.csv`` (one row per case), both atomically."""
    sweep_dir = Path(sweep_dir)
    tmp = sweep_dir / f".summary.{os.getpid()}.tmp.nc"
    ds.to_netcdf(tmp, engine="h5netcdf")
    paths = [commit_file(tmp, sweep_dir / "summary.nc")]
    fields = [k for k in ds.coords if k != "case" and "display_unit" in ds[k].attrs]
    metric_vars = [k for k in ds.data_vars if k not in ("status", "error", "case_hash", "result_file", "attempts",
                                                        "wall_time_s")]
    flat = ds.stack(_row=list(ds[metric_vars[0]].dims)) if metric_vars else ds.stack(_row=list(ds.dims))
    out = io.StringIO()
    w = csv.writer(out)
    w.writerow([_column(f, ds[f].attrs["display_unit"]) for f in fields] + metric_vars +
               ["status", "error", "attempts", "wall_time_s", "case_hash", "result_file"])
    n = flat.sizes["_row"]
    disp = {f: flat[f].values / float(ds[f].attrs.get("display_factor", 1.0) or 1.0) for f in fields}
    for i in range(n):
        row = [f"{disp[f][i]:.10g}" for f in fields]
        row += [f"{float(flat[k].values[i]):.8g}" for k in metric_vars]
        row += [str(flat["status"].values[i]), str(flat["error"].values[i]), int(flat["attempts"].values[i]),
                f"{float(flat['wall_time_s'].values[i]):.4g}", str(flat["case_hash"].values[i]),
                str(flat["result_file"].values[i])]
        w.writerow(row)
    paths.append(atomic_write_bytes(sweep_dir / "summary.csv", out.getvalue().encode()))
    return paths
