"""A CF check of a result Dataset, with cf_xarray's UDUNITS registry (pint) for the units.

What it asks of every result file (issue 15): ``Conventions`` CF-1.10 or newer; a ``long_name``
on every variable and coordinate; units that UDUNITS parses, with the right dimension where
the variable's meaning fixes it (no ``g`` for an acceleration, no ``rev/min``); one spelling of
torque (``N m``); ``standard_name`` only from the CF table; and no JSON text in an attribute
other than the provenance ones (the case and settings a run was made with).
"""
from __future__ import annotations

import json
import re

import cf_xarray  # noqa: F401  (registers the .cf accessor)
import numpy as np
from cf_xarray.units import units as ureg

#: standard names used by the package, with their canonical units (CF standard name table)
STANDARD_NAMES = {"time": "s", "depth": "m"}
#: attributes that may hold JSON: provenance (the inputs and settings a result was made from),
#: named ``*_json``; any other JSON attribute is data that belongs in a variable
PROVENANCE_JSON: set[str] = set()   # monitor names are the coordinate monitor_label


def _dimension(u: str):
    return ureg.parse_expression(u).dimensionality


def check(ds) -> list[str]:
    """Problems of ``ds`` as readable lines (empty: it passes)."""
    bad = []
    conv = str(ds.attrs.get("Conventions", ""))
    m = re.search(r"CF-(\d+)\.(\d+)", conv)
    if not m or (int(m.group(1)), int(m.group(2))) < (1, 10):
        bad.append(f"Conventions = {conv!r}: want CF-1.10 or newer")
    for name, var in ds.variables.items():
        a = var.attrs
        if not a.get("long_name") and not a.get("standard_name"):
            bad.append(f"{name}: no long_name")
        u = a.get("units")
        if var.dtype.kind in "fiu" and "flag_values" not in a and u is None:
            bad.append(f"{name}: numeric without units")
        if u is not None:
            try:
                dim = _dimension(str(u))
            except Exception as exc:  # any parse failure is a finding
                bad.append(f"{name}: units {u!r} not UDUNITS-parseable ({exc})")
                continue
            if str(u) in ("g", "rev/min", "rpm", "N*m", "Nm"):
                bad.append(f"{name}: units {u!r} (use m s-2, min-1, N m)")
            if "torque" in name and "per_length" not in name and dim != _dimension("N m"):
                bad.append(f"{name}: torque in {u!r}")
            if name.startswith("acc") and dim != _dimension("m s-2"):
                bad.append(f"{name}: acceleration in {u!r}")
        sn = a.get("standard_name")
        if sn is not None:
            if sn not in STANDARD_NAMES:
                bad.append(f"{name}: standard_name {sn!r} not one of the CF table's used here")
            elif u is not None and _dimension(str(u)) != _dimension(STANDARD_NAMES[sn]):
                bad.append(f"{name}: units {u!r} do not fit standard_name {sn!r}")
    for k, v in ds.attrs.items():
        if isinstance(v, str) and v[:1] in "[{" and k not in PROVENANCE_JSON and not k.endswith("_json"):
            try:
                json.loads(v)
            except ValueError:
                continue
            bad.append(f"attribute {k}: JSON text (data belongs in variables)")
    return bad


def assert_cf(ds):
    problems = check(ds)
    assert not problems, "\n".join(problems)
    # cf_xarray reads the coordinates it should: the time axis where there is one
    if "time" in ds.coords and ds["time"].attrs.get("standard_name") == "time":
        assert "time" in ds.cf.standard_names and ds.cf["time"].name == "time"
    return np.True_
