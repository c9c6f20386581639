"""Conventions of every result file: CF metadata for Datasets, one CSV style for tables.

netCDF results follow the CF conventions (``Conventions = "CF-1.10"``): every variable has a
``long_name`` and UDUNITS units (``N m`` for torque, ``m s-2`` for acceleration, ``min-1`` for
revolutions per minute), ``standard_name`` where the CF table has one (``time``, ``depth``),
coordinates are coordinates, and data is never a JSON string in an attribute.

CSV tables use one header style: ``name [unit]``, where ``name`` is the Dataset variable's
name and ``unit`` its UDUNITS ``units`` (no brackets for dimensionless and text columns), and
floats are written rounded to :data:`CSV_DIGITS` significant digits.
"""
from __future__ import annotations

import csv
import datetime as _dt
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

CONVENTIONS = "CF-1.10"
CSV_DIGITS = 6   # significant digits of every float in a CSV table


def var(units: str | None, long_name: str, standard_name: str | None = None, **extra) -> dict:
    """Attributes of one variable (``units`` None for text and flags)."""
    a = {"long_name": long_name}
    if units is not None:
        a["units"] = units
    if standard_name:
        a["standard_name"] = standard_name
    a.update(extra)
    return a


def global_attrs(title: str, analysis: str, case_name: str = "", **extra) -> dict:
    """Global attributes of a result file: CF version, title, source, history, case name."""
    from . import __version__
    now = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    a = {"Conventions": CONVENTIONS, "title": title, "source": f"drillstring {__version__}",
         "history": f"{now} written by drillstring {__version__} ({analysis})",
         "analysis": analysis, "case_name": case_name, "drillstring_version": __version__}
    a.update(extra)
    return a


def scalar_attrs(info: dict, prefix: str = "") -> dict:
    """A flat dict of provenance scalars as netCDF attributes (numbers and strings only)."""
    out = {}
    for k, v in info.items():
        if isinstance(v, bool):
            out[prefix + k] = int(v)
        elif isinstance(v, (int, float, str, np.integer, np.floating)):
            out[prefix + k] = v
        elif isinstance(v, (list, tuple)) and all(isinstance(x, (int, float)) for x in v):
            out[prefix + k] = np.asarray(v, float)
    return out


def header(name: str, units: str | None) -> str:
    """The CSV column header of a variable: ``name [unit]`` (bare ``name`` if dimensionless)."""
    return name if units in (None, "", "1") else f"{name} [{units}]"


def _fmt(v):
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v)).lower()
    if isinstance(v, (float, np.floating)):
        return "" if np.isnan(v) else f"{float(v):.{CSV_DIGITS}g}"
    if isinstance(v, (np.integer,)):
        return int(v)
    return v


def write_rows(path, headers: Sequence[str], rows: Iterable[Sequence]) -> Path:
    """Write a CSV table with the given headers (see :func:`header`), floats rounded."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(list(headers))
        for r in rows:
            w.writerow([_fmt(v) for v in r])
    return path


def dataset_csv(ds, path, variables: Sequence[str], dims: Sequence[str]) -> Path:
    """Write ``variables`` of a Dataset as a tidy CSV over ``dims`` (the coordinates first).

    Headers are the Dataset's names with its units (:func:`header`); a flag variable with
    ``flag_values``/``flag_meanings`` is written as its meaning.
    """
    import xarray as xr
    axes = [ds[d] for d in dims]
    cols = [xr.broadcast(a, *axes)[0].transpose(*dims).values.ravel() for a in axes]
    heads = [header(d, ds[d].attrs.get("units")) for d in dims]
    for v in variables:
        da = ds[v]
        vals = xr.broadcast(da, *axes)[0].transpose(*dims).values.ravel()
        if "flag_values" in da.attrs:
            names = str(da.attrs["flag_meanings"]).split()
            lut = dict(zip(np.atleast_1d(da.attrs["flag_values"]).tolist(), names))
            vals = np.array([lut.get(int(x), str(x)) for x in vals], dtype=object)
        cols.append(vals)
        heads.append(header(v, da.attrs.get("units")))
    return write_rows(path, heads, zip(*cols))
