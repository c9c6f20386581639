"""WITSML 1.4.1 log XML: a rig log as ``<logs><log>`` with ``<logCurveInfo>`` and ``<logData>``.

Read (:func:`read_witsml_log`, called by :func:`drillstring.field.log.read_log` for a file that
starts with ``<``) with the standard library's :mod:`xml.etree.ElementTree` as the survey reader
(:mod:`drillstring.well.survey_file`) reads WITSML 1.4.1 trajectories: namespaces ignored by
local tag name, no DOCTYPE or ENTITY declarations (entity expansion refused outright). The parts
of the 1.4.1 ``obj_log`` schema read (http://www.witsml.org/schemas/1series)::

    <logs version="1.4.1.1"><log uidWell=… uid=…>
      <indexType>measured depth | elapsed time | date time | …</indexType>
      <indexCurve>TIME</indexCurve>   <nullValue>-999.25</nullValue>
      <logCurveInfo uid=…><mnemonic>HKLD</mnemonic><unit>klbf</unit><nullValue/>
                          <typeLogData>double | date time | …</typeLogData></logCurveInfo> …
      <logData><mnemonicList>TIME,DBTM,HKLD,…</mnemonicList><unitList>s,m,klbf,…</unitList>
               <data>0,1200,118.8,…</data> …</logData>
    </log></logs>

Columns of ``<data>`` follow ``<mnemonicList>`` (1.4.1); without one, the order of the
``<logCurveInfo>`` elements (1.3.1 style, by ``columnIndex`` where given). Units come from
``<unitList>`` or each curve's ``<unit>`` (they must agree). Mnemonics map to the log's
channels by the same rules as CSV and LAS headers (:data:`drillstring.field.log.CHANNELS`:
TIME, DBTM, HKLD, TQA, BVEL, RPMA, SWOB …); the index curve is the time (``date time``,
``elapsed time``) or the bit depth (``measured depth``) when its mnemonic says nothing else. A
``date time`` curve (ISO 8601) becomes seconds from its first sample. Empty values and the
curve's (or the log's) null value are gaps. Refused with a
:class:`~drillstring.errors.CaseError` naming the curve: an index curve that is not among the
curves, a unit that is not one (:class:`~drillstring.errors.UnitError`), a ``<data>`` row with
more or fewer values than curves, text in a number curve.

:func:`write_witsml_log` writes a :class:`~drillstring.field.log.FieldLog` in this form (the
test fixture ``tests/field/data/field_log_slice_witsml.xml`` is a slice of the bundled
synthetic log written by it: ``examples/field_calibration/make_witsml_slice.py``).
"""
from __future__ import annotations

import csv
import datetime as _dt
import re
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from ..errors import CaseError
from ..well.survey_file import parse_witsml
from .log import CHANNELS, FIELD, FieldLog, _build, _unit_scale

__all__ = ["read_witsml_log", "write_witsml_log", "NAMESPACE", "MNEMONICS"]

NAMESPACE = "http://www.witsml.org/schemas/1series"
#: index types of a time-indexed log (WITSML 1.4.1 LogIndexType); the others are depths
_TIME_INDEX = ("date time", "elapsed time")
#: channel -> (mnemonic, description) written by :func:`write_witsml_log` (rig mnemonics, WITS names)
MNEMONICS = {"time": ("TIME", "elapsed time"), "bit_depth": ("DBTM", "bit depth, MD"),
             "hole_depth": ("DMEA", "hole depth, MD"), "hook_load": ("HKLD", "hook load"),
             "surface_torque": ("TQA", "surface torque"), "block_speed": ("BVEL", "block speed, up positive"),
             "rpm": ("RPMA", "surface rotary speed"), "wob": ("SWOB", "weight on bit")}
#: units written: SI rig units (as the bundled CSV) or oilfield units, in WITSML uom spelling
_WRITE_UNITS = {"si": {"time": "s", "bit_depth": "m", "hole_depth": "m", "hook_load": "kN", "surface_torque": "kN.m",
                       "block_speed": "m/s", "rpm": "rpm", "wob": "kN"},
                "field": {"time": "s", "bit_depth": "ft", "hole_depth": "ft", "hook_load": "klbf",
                          "surface_torque": "kft.lbf", "block_speed": "ft/min", "rpm": "rpm", "wob": "klbf"}}


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _child(elem, name: str):
    return next((c for c in elem if _local(c.tag) == name), None)


def _text(elem, name: str) -> str | None:
    c = _child(elem, name)
    return None if c is None or c.text is None else c.text.strip()


def _split(text: str) -> list[str]:
    """A comma list (``<mnemonicList>``, ``<data>``); quoted values may hold commas."""
    return [v.strip() for v in next(csv.reader([text or ""]))] if (text or "").strip() else []


def _seconds(cells: list[str], where) -> np.ndarray:
    """ISO 8601 date-times -> seconds from the first one (naive times read as UTC)."""
    out = np.full(len(cells), np.nan)
    for k, c in enumerate(cells):
        if not c:
            continue
        try:
            t = _dt.datetime.fromisoformat(c.replace("Z", "+00:00") if c.endswith("Z") else c)
        except ValueError:
            raise CaseError(where(k), c, "an ISO 8601 date and time (2026-12-15T01:02:03Z)") from None
        if t.tzinfo is None:
            t = t.replace(tzinfo=_dt.timezone.utc)
        out[k] = t.timestamp()
    first = out[np.isfinite(out)]
    return out - first[0] if first.size else out


def read_witsml_log(path: Path, text: str) -> FieldLog:
    """The log of a WITSML 1.4.1 ``<logs>`` document (see the module docstring), in SI."""
    path = Path(path)
    fname = path.name
    root = parse_witsml(path, text, FIELD)
    logs = [e for e in root.iter() if _local(e.tag) == "log"]
    if not logs:
        what = "a WITSML trajectory (a survey: well.survey_file)" if any(
            _local(e.tag) == "trajectory" for e in root.iter()) else f"<{_local(root.tag)}>"
        raise CaseError(FIELD, str(path), f"has no WITSML <log> element (it is {what}); a rig log is "
                                          f"<logs><log> with <logCurveInfo> and <logData>")
    if len(logs) > 1:
        raise CaseError(FIELD, str(path), f"has {len(logs)} <log> elements; one per file is read")
    lg = logs[0]
    index_type = (_text(lg, "indexType") or "").lower()
    index_curve = _text(lg, "indexCurve")
    log_null = _text(lg, "nullValue")

    infos = {}
    order = []
    for k, ci in enumerate(c for c in lg if _local(c.tag) == "logCurveInfo"):
        mnem = _text(ci, "mnemonic")
        if not mnem:
            raise CaseError(f"{fname}: logCurveInfo {k + 1} (uid {ci.get('uid')!r})", mnem, "needs a <mnemonic>")
        col = _text(ci, "columnIndex")
        infos[mnem] = {"unit": _text(ci, "unit"), "type": (_text(ci, "typeLogData") or "").lower(),
                       "null": _text(ci, "nullValue")}
        order.append((int(col) if col and col.isdigit() else k + 1, k, mnem))
    data_el = _child(lg, "logData")
    if data_el is None:
        raise CaseError(FIELD, str(path), "the <log> has no <logData>")
    mnemonics = _split(_text(data_el, "mnemonicList") or "")
    if not mnemonics:                       # WITSML 1.3.1: columns in logCurveInfo order
        mnemonics = [m for *_, m in sorted(order)]
    if not mnemonics:
        raise CaseError(FIELD, str(path), "the <log> names no curves (no <mnemonicList>, no <logCurveInfo>)")
    dup = sorted({m for m in mnemonics if mnemonics.count(m) > 1})
    if dup:
        raise CaseError(f"{fname}: <mnemonicList>", ",".join(dup), "each curve once")
    unit_list = _split(_text(data_el, "unitList") or "")
    if unit_list and len(unit_list) != len(mnemonics):
        raise CaseError(f"{fname}: <unitList>", ",".join(unit_list),
                        f"one unit per curve of <mnemonicList> ({len(mnemonics)}: {','.join(mnemonics)})")
    units: list[str | None] = []
    for j, m in enumerate(mnemonics):
        info_unit = (infos.get(m) or {}).get("unit")
        listed = unit_list[j] if unit_list else None
        if listed and info_unit and listed != info_unit:
            raise CaseError(f"{fname}: curve {m!r}", listed, f"the unit its <logCurveInfo> gives ({info_unit!r}); "
                                                            "<unitList> and <logCurveInfo> disagree")
        units.append(listed or info_unit or None)
    if not index_curve:
        raise CaseError(f"{fname}: <indexCurve>", "missing", f"the mnemonic of the index curve, one of "
                                                            f"{','.join(mnemonics)}")
    if index_curve not in mnemonics:
        raise CaseError(f"{fname}: index curve {index_curve!r}", index_curve,
                        f"a curve of the log's data: {','.join(mnemonics)}")
    jx = mnemonics.index(index_curve)

    rows = [d for d in data_el if _local(d.tag) == "data"]
    if len(rows) < 2:
        raise CaseError(FIELD, str(path), f"needs at least two <data> rows (has {len(rows)})")
    # file line of each <data> (for messages); the row number where the count does not match
    starts = [m.start() for m in re.finditer(r"<(?:[\w.-]+:)?data\b", text)]
    if len(starts) == len(rows):
        newlines = np.flatnonzero(np.frombuffer(text.encode("utf-32-le"), dtype="<u4") == 10)
        lines = np.searchsorted(newlines, np.asarray(starts)) + 1
    else:
        lines = np.arange(1, len(rows) + 1)
    n = len(mnemonics)
    cells = []
    for k, d in enumerate(rows):
        vals = _split(d.text or "")
        if len(vals) != n:
            which = (f"curve {mnemonics[len(vals)]!r} and after have no value" if len(vals) < n
                     else f"{len(vals) - n} value(s) after the last curve {mnemonics[-1]!r}")
            raise CaseError(f"{fname}: <data> row {k + 1}, line {lines[k]}", f"{len(vals)} values",
                            f"{n}, one per curve of <mnemonicList> ({','.join(mnemonics)}): {which}")
        cells.append(vals)
    table = list(zip(*cells))

    # which curves the log uses: the same header rules as CSV and LAS, plus the index curve
    forced = {}
    if index_type in _TIME_INDEX:
        forced["time"] = jx
    elif index_type:
        forced["bit_depth"] = jx
    from .log import _match, _name_of
    used = set(_match([_name_of(m) for m in mnemonics]).values()) | {jx}
    columns = []
    for j, m in enumerate(mnemonics):
        info = infos.get(m) or {}
        null = info.get("null") or log_null
        col_cells = table[j]
        where = lambda k, m=m: f"{fname}: curve {m!r}, <data> row {k + 1}, line {lines[k]}"
        if info.get("type") == "date time" or (j == jx and index_type == "date time"):
            columns.append(_seconds(list(col_cells), where))
            units[j] = "s"
            continue
        col = np.full(len(col_cells), np.nan)
        for k, c in enumerate(col_cells):
            if not c or (null is not None and c == null):
                continue
            try:
                col[k] = float(c)
            except ValueError:
                if j in used:
                    raise CaseError(where(k), c, "expected a number") from None
                break              # a text curve the log does not use
        columns.append(col)
    out = _build(path, mnemonics, units, columns, lines, item="curve", forced=forced)
    if index_type in _TIME_INDEX and out.time is None:
        raise CaseError(f"{fname}: index curve {index_curve!r}", index_type, "a time curve (s) for a time index")
    return out


def _fmt(v: float) -> str:
    # 10 significant digits: a value read from a 6-digit CSV and written back is the same decimal
    return f"{v:.10g}"


def write_witsml_log(lg: FieldLog, path: str | Path, *, index: str = "time", units: str = "si",
                     start: _dt.datetime | None = None, null: str = "-999.25", name: str = "") -> Path:
    """Write ``lg`` as a WITSML 1.4.1 ``<logs><log>`` document.

    ``index``: ``"time"`` (``elapsed time`` in s; or ``date time`` ISO 8601 strings when
    ``start``, a timezone-aware datetime of the first sample, is given) or ``"depth"``
    (``measured depth``, the bit depth: the log must be monotone in it). ``units``: ``"si"``
    (s, m, kN, kN.m, m/s, rpm, as the bundled CSV) or ``"field"`` (ft, klbf, kft.lbf, ft/min).
    Gaps (NaN) are written as ``null``.
    """
    path = Path(path)
    if index not in ("time", "depth"):
        raise CaseError("index", index, "'time' or 'depth'")
    if units not in _WRITE_UNITS:
        raise CaseError("units", units, "'si' or 'field'")
    uom = _WRITE_UNITS[units]
    chans = [c for c in MNEMONICS if lg.has(c)]
    key = "time" if index == "time" else "bit_depth"
    if key not in chans:
        raise CaseError("index", index, f"a log with a {key} channel")
    chans.remove(key)
    chans.insert(0, key)
    if index == "depth":
        d = np.diff(lg.bit_depth)
        if not (np.all(d > 0) or np.all(d < 0)):
            raise CaseError("index", index, "a bit depth that only increases or only decreases (a depth index)")
    datetime_index = index == "time" and start is not None
    scale = {c: _unit_scale(uom[c], CHANNELS[c][0], c) for c in chans}
    mnem = [MNEMONICS[c][0] for c in chans]
    unit_list = ["" if (datetime_index and c == "time") else uom[c] for c in chans]

    def cell(c, k):
        v = getattr(lg, c)[k]
        if not np.isfinite(v):
            return null
        if datetime_index and c == "time":
            return (start + _dt.timedelta(seconds=float(v))).isoformat().replace("+00:00", "Z")
        return _fmt(v / scale[c])

    first, last = cell(key, 0), cell(key, lg.n - 1)
    ind = "      "
    out = ['<?xml version="1.0" encoding="UTF-8"?>',
           f'<logs xmlns="{NAMESPACE}" version="1.4.1.1">',
           '  <log uidWell="W-SYNTHETIC" uidWellbore="WB-SYNTHETIC" uid="L-SYNTHETIC">',
           "    <nameWell>synthetic</nameWell>", "    <nameWellbore>synthetic</nameWellbore>",
           f"    <name>{escape(name or Path(lg.source).name or 'rig log')}</name>",
           f"    <indexType>{'date time' if datetime_index else 'elapsed time' if index == 'time' else 'measured depth'}"
           "</indexType>"]
    if datetime_index:
        out += [f"    <startDateTimeIndex>{first}</startDateTimeIndex>", f"    <endDateTimeIndex>{last}</endDateTimeIndex>"]
    else:
        out += [f'    <startIndex uom="{uom[key]}">{first}</startIndex>', f'    <endIndex uom="{uom[key]}">{last}</endIndex>']
    direction = "decreasing" if index == "depth" and lg.bit_depth[-1] < lg.bit_depth[0] else "increasing"
    out += [f"    <direction>{direction}</direction>", f"    <indexCurve>{mnem[0]}</indexCurve>",
            f"    <nullValue>{escape(null)}</nullValue>"]
    for c, m, u in zip(chans, mnem, unit_list):
        typ = "date time" if (datetime_index and c == "time") else "double"
        out += [f'    <logCurveInfo uid="{m}">', f"{ind}<mnemonic>{m}</mnemonic>"]
        if u:
            out.append(f"{ind}<unit>{escape(u)}</unit>")
        out += [f"{ind}<curveDescription>{MNEMONICS[c][1]}</curveDescription>", f"{ind}<typeLogData>{typ}</typeLogData>",
                "    </logCurveInfo>"]
    out += ["    <logData>", f"{ind}<mnemonicList>{','.join(mnem)}</mnemonicList>",
            f"{ind}<unitList>{escape(','.join(unit_list))}</unitList>"]
    for k in range(lg.n):
        out.append(f"{ind}<data>{','.join(cell(c, k) for c in chans)}</data>")
    out += ["    </logData>", "  </log>", "</logs>", ""]
    path.write_text("\n".join(out), encoding="utf-8")
    return path
