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
from ..files import read_regular_file
from ..units import parse_quantity

#: Largest survey file read (bytes): 100 000 stations are about 3 MB.
MAX_SURVEY_BYTES = 256 * 2 ** 20
#: Deepest plausible MD (m): the longest wells drilled are ~15 km.
MAX_MD = 20_000.0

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
    raw = read_regular_file(path, "well.survey_file", MAX_SURVEY_BYTES)   # no FIFO, device or directory
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise CaseError("well.survey_file", str(path), f"is not UTF-8 text ({exc.reason} at byte {exc.start})") from None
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
    scale = {}
    for n, kind in (("md", "length"), ("inc", "angle"), ("azi", "angle")):
        try:
            scale[n] = parse_quantity(f"1 {units[n]}", kind, f"{path.name}: {n} unit")
        except CaseError as exc:   # name the column as written (the unit alone may be a fragment)
            raise CaseError(f"{path.name}: column {header[index[n]].strip()!r}", units[n], exc.allowed) from None
    cols = {n: [] for n in index}
    for row_no, row in enumerate(reader, start=2):
        for n, j in index.items():
            try:
                x = float(row[j])
                if not np.isfinite(x):
                    raise ValueError
                cols[n].append(x)
            except (ValueError, IndexError):
                raise CaseError(f"{path.name}: line {row_no}, column {header[j].strip()!r}",
                                row[j] if j < len(row) else "", "expected a finite number") from None
    md, inc, azi = (np.asarray(cols[n]) * scale[n] for n in ("md", "inc", "azi"))
    # plausibility (case.limits has the same bounds for inline stations): the value in the file's unit
    for n, arr, lo, hi, what in (("md", md, 0.0, MAX_MD, f"0–{MAX_MD:g} m"),
                                 ("azi", azi, -4 * np.pi, 4 * np.pi, "within ±720°")):
        bad = np.flatnonzero((arr < lo) | (arr > hi))
        if bad.size:
            k = int(bad[0])
            raise CaseError(f"{path.name}: line {k + 2}, column {header[index[n]].strip()!r}",
                            cols[n][k], f"outside the plausible range {what}")
    return md, inc, azi
