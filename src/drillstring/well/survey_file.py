"""Read survey stations from a CSV file whose header may carry units.

Recognised headers (case-insensitive): ``md``/``measured depth``, ``inc``/``inclination``,
``azi``/``azimuth`` (``azimuth grid`` too), with the unit in parentheses or brackets
(``Measured Depth ( ft )``, ``md [m]``) or as a suffix (``md_ft``, ``inc_deg``). Without a unit,
MD is in metres and angles in degrees. Lines starting with ``#`` are comments.
"""
from __future__ import annotations

import csv
import io
import re
from pathlib import Path

import numpy as np

from ..errors import CaseError
from ..units import parse_quantity

__all__ = ["read_survey_csv"]

_COLUMNS = {
    "md": re.compile(r"^(md|measured[ _]?depth)"),
    "inc": re.compile(r"^(inc|incl|inclination)"),
    "azi": re.compile(r"^(azi|azimuth|az)"),
}
_UNIT_IN_BRACKETS = re.compile(r"[\(\[]\s*([^\)\]]+?)\s*[\)\]]")
_SUFFIX = re.compile(r"_(m|ft|deg|rad|metres|meters|feet)$")


def _column_unit(header: str, default: str) -> str:
    m = _UNIT_IN_BRACKETS.search(header)
    if m:
        return m.group(1)
    m = _SUFFIX.search(header.strip().lower())
    return m.group(1) if m else default


def read_survey_csv(path: str | Path, md_unit: str = "m", angle_unit: str = "deg"
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stations (md m, inc rad, azi rad) from a CSV file.

    ``md_unit`` and ``angle_unit`` apply to columns whose header names no unit.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise CaseError("well.survey_file", str(path), f"cannot be read ({exc.strerror})") from None
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if len(lines) < 3:
        raise CaseError("well.survey_file", str(path), "needs a header line and at least two stations")
    reader = csv.reader(io.StringIO("\n".join(lines)))
    header = next(reader)
    index, units = {}, {}
    for j, h in enumerate(header):
        key = h.strip().lower()
        for name, pattern in _COLUMNS.items():
            if name not in index and pattern.match(key):
                index[name] = j
                units[name] = _column_unit(h, md_unit if name == "md" else angle_unit)
    missing = [n for n in ("md", "inc", "azi") if n not in index]
    if missing:
        raise CaseError("well.survey_file", str(path),
                        f"header {header} lacks column(s) {', '.join(missing)} (md, inc, azi)")
    scale = {
        "md": parse_quantity(f"1 {units['md']}", "length", f"{path.name}: md unit"),
        "inc": parse_quantity(f"1 {units['inc']}", "angle", f"{path.name}: inc unit"),
        "azi": parse_quantity(f"1 {units['azi']}", "angle", f"{path.name}: azi unit"),
    }
    cols = {n: [] for n in index}
    for row_no, row in enumerate(reader, start=2):
        for n, j in index.items():
            try:
                cols[n].append(float(row[j]))
            except (ValueError, IndexError):
                raise CaseError(f"{path.name}: line {row_no}, column {header[j].strip()!r}",
                                row[j] if j < len(row) else "", "expected a number") from None
    return tuple(np.asarray(cols[n]) * scale[n] for n in ("md", "inc", "azi"))
