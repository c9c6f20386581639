"""Conventions of every result file: CF metadata for Datasets, one CSV style for tables.

netCDF results follow the CF conventions (``Conventions = "CF-1.10"``): every variable has a
``long_name`` and UDUNITS units (``N m`` for torque, ``m s-2`` for acceleration, ``min-1`` for
revolutions per minute), ``standard_name`` where the CF table has one (``time``, ``depth``),
coordinates are coordinates, and data is never a JSON string in an attribute.

CSV tables use one header style, ``name_unit`` (:func:`header`): ``name`` is the Dataset
variable's name and ``unit`` a token spelling its units (:func:`unit_token`: ``md_m``,
``surface_torque_N_m``, ``contact_force_per_length_N_per_m``, ``dls_deg_per_30m``,
``frequency_Hz``); dimensionless and text columns carry the bare name. It is the style the
contracts of the stability and steering tables spell (``max_collision_force_N``,
``toolface_deg``), so every table uses it. Floats are written rounded to :data:`CSV_DIGITS`
significant digits. :func:`parse_header` reads a header back (this style, and ``name [unit]`` /
``name (unit)`` on input). docs/outputs.md lists the tokens.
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


#: UDUNITS spellings whose token the generic rule of :func:`unit_token` would not give well
_TOKEN_SPECIAL = {"min-1": "rpm", "rpm": "rpm", "9.80665 m s-2": "g0", "degree/(30 m)": "deg_per_30m",
                  "degree/(100 ft)": "deg_per_100ft", "percent": "pct", "%": "pct", "1/m": "per_m",
                  "m-1": "per_m", "1/s": "per_s", "s-1": "per_s"}
#: tokens of the units the package writes, with the UDUNITS units they stand for (for reading back)
_KNOWN_UNITS = ("m", "mm", "m2", "m3", "s", "Hz", "rad", "degree", "N", "kN", "N m", "kN m", "N/m", "N m/m",
                "Pa", "MPa", "kg", "kg/m", "kg m-3", "m/s", "m s-2", "rad/s", "rad/m", "min-1", "9.80665 m s-2",
                "degree/(30 m)", "degree/(100 ft)", "1/m", "1/s", "percent",
                # field display units (drillstring.display_units)
                "ft", "in", "klbf", "ft lbf", "lbf/ft", "ppg", "lb/ft", "ksi", "ft/min", "ft/h", "m/h")


def _term(t: str) -> tuple[str, bool]:
    """One factor of a UDUNITS product (``m``, ``s-2``, ``m2``) as (token text, in denominator)."""
    import re
    m = re.fullmatch(r"([A-Za-z]+)(-?\d*)", t)
    if not m:
        return t.replace(".", "p"), False
    base, exp = m.group(1), m.group(2)
    base = "deg" if base == "degree" else base
    if exp.startswith("-"):
        return base + ("" if exp == "-1" else exp[1:]), True
    return base + exp, False


def unit_token(units: str | None) -> str:
    """The CSV token of a UDUNITS ``units`` string: ``"N m"`` → ``N_m``, ``"N/m"`` → ``N_per_m``,
    ``"kg m-3"`` → ``kg_per_m3``, ``"degree"`` → ``deg``, ``"min-1"`` → ``rpm``,
    ``"9.80665 m s-2"`` → ``g0``; empty for dimensionless (``None``, ``""``, ``"1"``).

    Rule: factors of the numerator joined by ``_``, each factor of the denominator (after ``/``
    or with a negative exponent) prefixed by ``per_``, exponents as trailing digits (``m2``).
    """
    if units in (None, "", "1"):
        return ""
    u = str(units).strip()
    if u in _TOKEN_SPECIAL:
        return _TOKEN_SPECIAL[u]
    num_txt, _, den_txt = u.partition("/")
    num, den = [], []
    for t in num_txt.split():
        tok, below = _term(t)
        (den if below else num).append(tok)
    for t in den_txt.strip("()").split():
        tok, below = _term(t)
        (num if below else den).append(tok)
    out = "_".join(num) if num else ""
    for d in den:
        out += ("_per_" if out else "per_") + d
    return out.replace(" ", "")


_TOKENS = {unit_token(u): u for u in _KNOWN_UNITS}


def header(name: str, units: str | None) -> str:
    """The CSV column header of a variable: ``name_unit`` (:func:`unit_token`), bare ``name`` if
    dimensionless. A name that already ends with its token is not suffixed again (``rpm``)."""
    tok = unit_token(units)
    if not tok or name == tok or name.endswith("_" + tok):
        return name
    return f"{name}_{tok}"


def parse_header(text: str) -> tuple[str, str | None]:
    """(name, UDUNITS units or None) of a CSV header: ``name_unit`` with a token this package
    writes (longest token wins), or ``name [unit]`` / ``name (unit)`` (units returned as given)."""
    import re
    h = text.strip()
    m = re.fullmatch(r"(?P<name>[^\[\(]+?)\s*[\[\(]\s*(?P<unit>[^\]\)]+?)\s*[\]\)]", h)
    if m:
        return m["name"].strip(), m["unit"]
    if h in ("rpm",):
        return h, "min-1"
    best = None
    for tok, unit in _TOKENS.items():
        if h.endswith("_" + tok) and len(h) > len(tok) + 1 and (best is None or len(tok) > len(best[0])):
            best = (tok, unit)
    if best is None:
        return h, None
    return h[: -len(best[0]) - 1], best[1]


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


def attribute_labels(attrs, sizes, attr: str = "monitor_labels", dim: str = "monitor"):
    """The names in the JSON list attribute ``attr`` (an older file's, or a results store's
    internal one), or None when it is absent, not a list, or does not fit dimension ``dim``."""
    import json
    text = attrs.get(attr)
    if text is None:
        return None
    try:
        labels = [str(x) for x in (json.loads(text) if isinstance(text, str) else list(text))]
    except ValueError:
        return None
    return labels if sizes.get(dim, -1) == len(labels) else None


def labels_coordinate(ds, attr: str = "monitor_labels", name: str = "monitor_label", dim: str = "monitor",
                      long_name: str = "name of the monitor node"):
    """``ds`` with the JSON list attribute ``attr`` turned into the text coordinate ``name`` along
    ``dim`` (CF: no data as JSON in attributes; :func:`attribute_labels`). Returned unchanged when
    ``attr`` is absent or does not fit ``dim``."""
    labels = attribute_labels(ds.attrs, ds.sizes, attr, dim)
    if labels is None:
        return ds
    ds = ds.assign_coords({name: (dim, np.array(labels, dtype=str), var(None, long_name))})
    ds.attrs.pop(attr, None)
    return ds


def netcdf_encoding(ds, **extra) -> dict:
    """Per-variable encoding for writing ``ds``: ``extra`` (e.g. ``fletcher32=True``) on every
    non-empty array; text arrays as CF character arrays (``S1``), which HDF5 filters accept
    (variable-length strings are not suitable for filters)."""
    enc = {}
    for n, v in ds.variables.items():
        if not (v.ndim and v.size):
            continue
        e = dict(extra)
        if v.dtype.kind in "UO":
            e["dtype"] = "S1"
        enc[n] = e
    return enc
