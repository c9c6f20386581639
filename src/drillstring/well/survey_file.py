"""Read survey stations (MD, inclination, azimuth) from the files surveys come in.

Formats, told apart by their content:

* **delimited text** — comma, semicolon, tab or whitespace separated (sniffed from the header
  and the first stations; a semicolon file may use decimal commas). Headers (case-insensitive):
  ``md``/``measured depth``/``depth``, ``inc``/``incl``/``inclination``, ``azi``/``azimuth``
  (``azimuth grid`` too). The unit of a column is read from its header, in parentheses or
  brackets (``Measured Depth ( ft )``, ``md [m]``) or as a suffix (``md_ft``, ``inc_deg``), or
  from a **second header row** of units (``ft, deg, deg``). ``usft``/``ftUS`` is the US survey
  foot. Lines starting with ``#`` are comments.
* **LAS 2.0** deviation surveys (``~Version`` … ``~Curve`` … ``~ASCII``), read with lasio;
  units from the curve section (``M``, ``F``/``FT``, ``DEG``).
* **WITSML 1.4.1** trajectory XML (``<trajectorys>``/``<trajectory>``/``<trajectoryStation>`` with
  ``<md uom="ft">``, ``<incl uom="dega">``, ``<azi uom="dega">``).

A measured depth whose unit is given nowhere is refused: a survey in feet read as metres puts
every station 3.3 times deeper. Give ``survey_units`` (case field ``well.survey_units``, e.g.
``"ft"`` or ``{md = "ft", inc = "deg", azi = "deg"}``) for such files. Angles with no unit are
degrees (no survey tool reports radians).
"""
from __future__ import annotations

import csv
import io
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ..errors import CaseError
from ..files import read_text_file
from ..units import parse_quantity

#: Largest survey file read (bytes): 100 000 stations are about 3 MB.
MAX_SURVEY_BYTES = 256 * 2 ** 20
#: Deepest plausible MD (m): the longest wells drilled are ~15 km.
MAX_MD = 20_000.0

__all__ = ["read_survey", "read_survey_csv", "survey_units_of"]

FIELD = "well.survey_file"

_COLUMNS = {
    "md": re.compile(r"^(md|measured[ _]?depth|dept?h?\b|dmea)"),
    "inc": re.compile(r"^(inc|incl|inclination|devi|dev\b)"),
    "azi": re.compile(r"^(azi|azimuth|az|hazi|azim|dir)"),
}
_UNIT_IN_BRACKETS = re.compile(r"[\(\[]\s*([^\)\]]+?)\s*[\)\]]")
_SUFFIX = re.compile(r"_(m|ft|usft|ftus|deg|rad|metres|meters|feet)$")
# unit spellings of surveys (LAS, WITSML, vendors) → pint
_UNIT_ALIASES = {"f": "ft", "feet": "ft", "foot": "ft", "us ft": "usft", "us_ft": "usft", "ftus": "usft",
                 "survey ft": "usft", "m": "m", "meter": "m", "meters": "m", "metres": "m", "metre": "m",
                 "dega": "deg", "degrees": "deg", "degree": "deg", "°": "deg", "dd": "deg"}


def survey_units_of(value) -> dict[str, str]:
    """``survey_units`` as given (None, a length unit for MD, or a dict md/inc/azi) → dict."""
    if value is None:
        return {}
    if isinstance(value, str):
        return {"md": value}
    if isinstance(value, dict):
        bad = sorted(set(value) - {"md", "inc", "azi"})
        if bad:
            raise CaseError("well.survey_units", value, f"keys are md, inc, azi (not {', '.join(bad)})")
        return {k: str(v) for k, v in value.items()}
    raise CaseError("well.survey_units", value, "a length unit for MD (\"ft\") or a table {md, inc, azi}")


def _norm_unit(text: str) -> str:
    t = text.strip().strip("()[]").strip()
    low = t.lower()
    # LAS and vendors write units in capitals (FT, DEG, M); pint's names are case-sensitive
    return _UNIT_ALIASES.get(low, low if low in ("deg", "ft", "m", "rad", "usft", "in") else t)


def _scale(unit: str, kind: str, where: str) -> float:
    try:
        return parse_quantity(f"1 {_norm_unit(unit)}", kind, where)
    except CaseError as exc:
        raise CaseError(where, unit, exc.allowed) from None


def _column_unit(header: str) -> str | None:
    m = _UNIT_IN_BRACKETS.search(header)
    if m:
        return m.group(1)
    m = _SUFFIX.search(header.strip().lower())
    return m.group(1) if m else None


def _finish(path: Path, md, inc, azi, where, raw=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Finite values and plausible ranges (same bounds as inline stations), SI arrays out.

    ``raw``: ``{column: (values as written, unit)}`` so a refusal quotes the file's own number."""
    md, inc, azi = (np.asarray(a, float) for a in (md, inc, azi))
    if md.size < 2:
        raise CaseError(FIELD, str(path), "needs at least two stations")
    for n, arr in (("md", md), ("inc", inc), ("azi", azi)):
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            raise CaseError(where(n, int(bad[0])), "nan", "expected a finite number")
    for n, arr, lo, hi, what in (("md", md, 0.0, MAX_MD, f"0–{MAX_MD:g} m"),
                                 ("azi", azi, -4 * np.pi, 4 * np.pi, "within ±720°")):
        bad = np.flatnonzero((arr < lo) | (arr > hi))
        if bad.size:
            k = int(bad[0])
            if raw and n in raw:
                value = f"{raw[n][0][k]:g} {raw[n][1]}"
            else:
                value = f"{arr[k]:g} {'m' if n == 'md' else 'rad'}"
            raise CaseError(where(n, k), value, f"outside the plausible range {what}")
    return md, inc, azi


# ---------------------------------------------------------------- delimited text
def _is_number(text: str) -> bool:
    try:
        float(text.replace(",", "."))
        return True
    except ValueError:
        return False


def _split(line: str, delim: str | None) -> list[str]:
    if delim is None:
        return line.split()
    return next(csv.reader([line], delimiter=delim))


def _sniff(lines: list[str], min_fields: int = 3, field: str = FIELD, where: str | None = None,
           rows: str = "stations") -> str | None:
    """The delimiter giving the same number (≥ ``min_fields``: md, inc, azi for a survey) of
    fields on the header and the first data lines: tab, semicolon, comma, then runs of whitespace
    (None). Also the rig-log reader's (``drillstring.field.log``, 2 fields)."""
    sample = lines[: min(len(lines), 6)]
    for delim in ("\t", ";", ","):
        counts = {len(_split(ln, delim)) for ln in sample}
        if len(counts) == 1 and counts.pop() >= min_fields:
            return delim
    counts = {len(ln.split()) for ln in sample[1:]}
    if len(counts) == 1 and counts.pop() >= min_fields:
        return None
    raise CaseError(field, lines[0][:80] if where is None else where,
                    "cannot tell the delimiter (comma, semicolon, tab or whitespace) from the header and the "
                    f"first {rows}")


def _read_delimited(path: Path, text: str, given: dict[str, str], strict: bool = True):
    """``given`` units fill columns without one; ``strict``: a given unit that contradicts the
    file's is refused (False: the file's wins, ``given`` are only defaults)."""
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if len(lines) < 3:
        raise CaseError(FIELD, str(path), "needs a header line and at least two stations")
    delim = _sniff(lines)
    header = [h.strip() for h in _split(lines[0], delim)]
    index, units = {}, {}
    for j, h in enumerate(header):
        key = h.strip().lower()
        for name, pattern in _COLUMNS.items():
            if name not in index and pattern.match(key):
                index[name] = j
                units[name] = _column_unit(h)
    missing = [n for n in ("md", "inc", "azi") if n not in index]
    if missing:
        raise CaseError(FIELD, str(path), f"header {header} lacks column(s) {', '.join(missing)} (md, inc, azi)")
    body = lines[1:]
    second = [c.strip() for c in _split(body[0], delim)]
    if not all(_is_number(second[j]) for j in index.values() if j < len(second)):
        # a second header row of units ("ft; deg; deg" or "(ft) (deg) (deg)")
        for n, j in index.items():
            if j < len(second) and second[j]:
                units[n] = units[n] or second[j]
        body = body[1:]
    for n in ("md", "inc", "azi"):
        if n in given:
            if strict and units[n] and _norm_unit(units[n]) != _norm_unit(given[n]):
                raise CaseError("well.survey_units", given[n],
                                f"the file's {header[index[n]]!r} column says {units[n]!r}; give one of them")
            units[n] = units[n] or given[n]
    if units["md"] is None:
        raise CaseError(FIELD, str(path), f"the measured depth column {header[index['md']]!r} has no unit (none in "
                                          "its header nor on a second header row): write it ('md (ft)', "
                                          "'md_m') or give well.survey_units = \"ft\" (or \"m\")")
    where_col = lambda n: f"{path.name}: column {header[index[n]]!r}"
    scale = {"md": _scale(units["md"], "length", where_col("md")),
             "inc": _scale(units["inc"] or "deg", "angle", where_col("inc")),
             "azi": _scale(units["azi"] or "deg", "angle", where_col("azi"))}
    decimal_comma = delim == ";" and any("," in c for ln in body[:5] for c in _split(ln, delim))
    first_line = len(lines) - len(body) + 1
    cols = {n: [] for n in index}
    for k, ln in enumerate(body):
        row = _split(ln, delim)
        for n, j in index.items():
            cell = row[j].strip() if j < len(row) else ""
            try:
                cols[n].append(float(cell.replace(",", ".") if decimal_comma else cell))
            except ValueError:
                raise CaseError(f"{path.name}: station {k + 1} (line {first_line + k} without comments), column "
                                f"{header[j]!r}", cell, "expected a number") from None
    where = lambda n, k: f"{path.name}: station {k + 1}, column {header[index[n]]!r}"
    raw = {n: (np.asarray(cols[n]), units[n] or "deg") for n in ("md", "inc", "azi")}
    return _finish(path, *(np.asarray(cols[n]) * scale[n] for n in ("md", "inc", "azi")), where, raw)


# ---------------------------------------------------------------- LAS 2.0
def _read_las(path: Path, text: str, given: dict[str, str]):
    import lasio
    try:
        las = lasio.read(io.StringIO(text), ignore_header_errors=False)
    except Exception as exc:   # lasio raises many kinds on malformed files
        raise CaseError(FIELD, str(path), f"is not a readable LAS file ({type(exc).__name__}: "
                                          f"{str(exc).splitlines()[0][:100] if str(exc) else ''})") from None
    found = {}
    for curve in las.curves:
        key = curve.mnemonic.strip().lower()
        for name, pattern in _COLUMNS.items():
            if name not in found and pattern.match(key):
                found[name] = curve
    missing = [n for n in ("md", "inc", "azi") if n not in found]
    if missing:
        raise CaseError(FIELD, str(path), f"LAS curves {[c.mnemonic for c in las.curves]} lack "
                                          f"{', '.join(missing)} (DEPT/MD, INC/DEVI, AZI/AZIM)")
    vals, scale = {}, {}
    for n, kind in (("md", "length"), ("inc", "angle"), ("azi", "angle")):
        c = found[n]
        unit = (c.unit or "").strip() or given.get(n) or (None if n == "md" else "deg")
        if unit is None:
            raise CaseError(FIELD, str(path), f"LAS curve {c.mnemonic} has no unit: give well.survey_units")
        scale[n] = _scale(unit, kind, f"{path.name}: LAS curve {c.mnemonic}")
        vals[n] = np.asarray(c.data, float)
    null = las.well["NULL"].value if "NULL" in las.well else None
    keep = np.ones(vals["md"].size, bool)
    for n in vals:
        keep &= np.isfinite(vals[n]) & ((vals[n] != null) if null is not None else True)
    where = lambda n, k: f"{path.name}: LAS curve {found[n].mnemonic}, station {k + 1}"
    return _finish(path, *(vals[n][keep] * scale[n] for n in ("md", "inc", "azi")), where)


# ---------------------------------------------------------------- WITSML 1.4.1
def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def parse_witsml(path: Path, text: str, field: str = FIELD):
    """The root element of a WITSML document (trajectory here, log in ``drillstring.field``)."""
    # no document type declarations: entity expansion ("billion laughs") is refused outright
    if re.search(r"<!(DOCTYPE|ENTITY)", text, re.IGNORECASE):
        raise CaseError(field, str(path), "WITSML with a DOCTYPE or ENTITY declaration is not read")
    try:
        return ET.fromstring(text)
    except ET.ParseError as exc:
        raise CaseError(field, str(path), f"is not well-formed XML ({exc})") from None


def _read_witsml(path: Path, text: str, given: dict[str, str]):
    root = parse_witsml(path, text)
    trajs = [e for e in root.iter() if _local(e.tag) == "trajectory"]
    if not trajs:
        raise CaseError(FIELD, str(path), "has no WITSML <trajectory> element")
    if len(trajs) > 1:
        raise CaseError(FIELD, str(path), f"has {len(trajs)} trajectories; one per file is read")
    stations = [e for e in trajs[0] if _local(e.tag) == "trajectoryStation"]
    md, inc, azi = [], [], []
    factors: dict[tuple[str, str], float] = {}
    for k, st in enumerate(stations):
        row = {}
        for child in st:
            name = {"md": "md", "incl": "inc", "azi": "azi"}.get(_local(child.tag))
            if name is None:
                continue
            uom = child.get("uom") or given.get(name) or (None if name == "md" else "deg")
            where = f"{path.name}: trajectoryStation {k + 1} <{_local(child.tag)}>"
            if uom is None:
                raise CaseError(where, child.text, "has no uom attribute: give well.survey_units")
            key = (name, uom)
            if key not in factors:
                factors[key] = _scale(uom, "length" if name == "md" else "angle", where)
            try:
                row[name] = float(child.text) * factors[key]
            except (TypeError, ValueError):
                raise CaseError(where, child.text, "expected a number") from None
        if set(row) != {"md", "inc", "azi"}:
            raise CaseError(f"{path.name}: trajectoryStation {k + 1}", sorted(row), "needs <md>, <incl> and <azi>")
        md.append(row["md"]); inc.append(row["inc"]); azi.append(row["azi"])
    order = np.argsort(md, kind="stable")   # WITSML does not promise stations in MD order
    where = lambda n, k: f"{path.name}: trajectoryStation {int(order[k]) + 1} <{ {'inc': 'incl'}.get(n, n) }>"
    return _finish(path, np.asarray(md)[order], np.asarray(inc)[order], np.asarray(azi)[order], where)


# ---------------------------------------------------------------- entry points
def read_survey(path: str | Path, survey_units=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stations (md m, inc rad, azi rad) from a delimited-text, LAS 2.0 or WITSML 1.4.1 file.

    ``survey_units``: None, a length unit for MD (``"ft"``), or a dict with any of ``md``,
    ``inc``, ``azi`` — for columns whose file names no unit. Raises :class:`CaseError`.
    """
    path = Path(path)
    given = survey_units_of(survey_units)
    text = read_text_file(path, FIELD, MAX_SURVEY_BYTES)
    kind = data_format(path, text)
    if kind == "witsml":
        return _read_witsml(path, text, given)
    if kind == "las":
        return _read_las(path, text, given)
    return _read_delimited(path, text, given)


def data_format(path: Path, text: str) -> str:
    """"witsml" (XML), "las" (a ``~V`` section first, or a .las file) or "delimited": how a
    survey or a rig log (``drillstring.field.log``) is read."""
    head = text.lstrip()[:400]
    if head.startswith("<"):
        return "witsml"
    if re.match(r"~v", head, re.IGNORECASE) or Path(path).suffix.lower() == ".las":
        return "las"
    return "delimited"


def read_survey_csv(path: str | Path, md_unit: str | None = "m", angle_unit: str = "deg"
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Delimited-text survey; ``md_unit``/``angle_unit`` for columns whose header names no unit
    (the first version's API, metres by default; ``md_unit=None`` refuses such a file as case
    files do). :func:`read_survey` reads every format and is what a case uses."""
    units = {"inc": angle_unit, "azi": angle_unit}
    if md_unit is not None:
        units["md"] = md_unit
    path = Path(path)
    return _read_delimited(path, read_text_file(path, FIELD, MAX_SURVEY_BYTES), units, strict=False)
