"""Rig logs in: bit depth, hook load, surface torque, block speed, rpm and WOB, in SI.

Formats, told apart by their content (as the survey reader, :mod:`drillstring.well.survey_file`,
whose delimiter sniffing, header-unit parsing and length units this reuses):

* **delimited text** (comma, semicolon, tab or whitespace): one header row naming each column
  with its unit, ``name [unit]`` or ``name (unit)`` (``hook_load [klbf]``, ``bit depth (ft)``),
  or ``name_unit`` with an SI token as the package's own tables write them (``hook_load_N``,
  ``bit_depth_m``, ``surface_torque_N_m``; docs/outputs.md), or a second header row of units. Lines starting with ``#`` are comments; empty cells are gaps.
* **LAS 2.0** (``~Version`` … ``~Curve`` … ``~ASCII``), read with lasio: curve mnemonics and
  units (``DBTM .M``, ``HKLD .KLB``, ``TQA .KFT.LBF``, ``RPM .RPM``); NULL values are gaps.
* **WITSML 1.4.1 log XML** (``<logs><log>`` with ``<logCurveInfo>`` and ``<logData>``; depth- or
  time-indexed), read with the standard library's XML parser as the survey reader reads WITSML
  trajectories: :mod:`drillstring.field.witsml`. Curve mnemonics and units map by the rules below.

Columns (case-insensitive; rig mnemonics in brackets). ``bit_depth`` and ``hook_load`` are
required, the others optional:

================ ======================================== ==================================
channel          header names                              units (examples)
================ ======================================== ==================================
time             time, elapsed_time (TIME, ETIM)           s, min, h
bit_depth        bit_depth, bit md (DBTM, BDEP); else       m, ft, usft
                 depth / md (DEPT) when no bit depth
hole_depth       hole_depth (DMEA, HDEP)                    m, ft
hook_load        hook_load (HKLD, HKLA)                     kN, klbf (KLB), t (tonne-force), lbf
surface_torque   surface_torque, torque (TQA, STOR, TORQ)   kN*m (KN.M), ft*lbf, kft*lbf
block_speed      block_speed, hook_speed (BVEL); + up       m/s, m/min, ft/min, m/h
rpm              rpm, surface_rpm (RPMA, SRPM)              rpm
wob              wob (SWOB, WOBA)                           kN, klbf, t
================ ======================================== ==================================

Every physical column must say its unit (a hook load in klbf read as kN is off by 4.4); a
missing unit, a log without a bit depth, time that does not increase, or (see :func:`check_depths`)
a bit depth beyond the well's TD is refused with a :class:`~drillstring.errors.CaseError` that
names the file, the column and the line.
"""
from __future__ import annotations

import io
import logging
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..errors import CaseError, UnitError
from ..files import read_text_file
from ..units import parse_quantity
# the survey reader's delimited-text helpers: one header-unit parser and field splitter for both
from ..well.survey_file import _column_unit, _is_number, _norm_unit, _sniff, _split, data_format

log = logging.getLogger(__name__)

__all__ = ["FieldLog", "read_log", "check_depths", "CHANNELS", "MAX_LOG_BYTES"]

#: Largest log read (bytes): a day at 1 Hz with 10 columns is about 6 MB.
MAX_LOG_BYTES = 512 * 2 ** 20
FIELD = "LOG"

#: channel -> (quantity kind of drillstring.units, header pattern on the name without its unit)
CHANNELS: dict[str, tuple[str, re.Pattern]] = {
    "time": ("time", re.compile(r"^(time|elapsed[ _]?time|etim|tim|t)$")),
    "bit_depth": ("length", re.compile(r"^(bit[ _]?depth|bit[ _]?md|dbtm|bdep|bitdep)$")),
    "hole_depth": ("length", re.compile(r"^(hole[ _]?depth|dmea|hdep|hole[ _]?md)$")),
    "hook_load": ("force", re.compile(r"^(hook[ _]?load|hkld|hkla|hkl|hookload)$")),
    "surface_torque": ("torque", re.compile(r"^(surface[ _]?torque|torque|tqa|stor|torq|tq|rotary[ _]?torque)$")),
    "block_speed": ("velocity", re.compile(r"^(block[ _]?speed|hook[ _]?speed|bvel|blkspd|trip[ _]?speed)$")),
    "rpm": ("angular_velocity", re.compile(r"^(rpm|surface[ _]?rpm|rpma|srpm|rotary[ _]?speed)$")),
    "wob": ("force", re.compile(r"^(wob|swob|woba|weight[ _]?on[ _]?bit)$")),
}
# a plain "depth"/"md" column is the bit depth when no column says bit depth (trip logs indexed by it)
_DEPTH_FALLBACK = re.compile(r"^(depth|md|dept|measured[ _]?depth)$")

# rig spellings of units (LAS capitals, dots for products) -> pint
_ALIASES = {
    "force": {"kn": "kN", "n": "N", "klb": "klbf", "klbs": "klbf", "kips": "klbf", "kip": "klbf", "klbf": "klbf",
              "lb": "lbf", "lbs": "lbf", "lbf": "lbf", "t": "tf", "tf": "tf", "kkgf": "tf", "kdan": "10 kN",
              "dan": "daN", "mn": "MN"},
    "torque": {"kn.m": "kN*m", "knm": "kN*m", "kn-m": "kN*m", "kn*m": "kN*m", "kn·m": "kN*m", "n.m": "N*m",
               "nm": "N*m", "n-m": "N*m", "n*m": "N*m", "n·m": "N*m", "ft.lbf": "ft*lbf", "ft-lbf": "ft*lbf",
               "ftlbf": "ft*lbf", "lbf.ft": "ft*lbf", "ft.lb": "ft*lbf", "ft-lb": "ft*lbf", "lb.ft": "ft*lbf",
               "ft*lbf": "ft*lbf", "kft.lbf": "kft*lbf", "kft-lbf": "kft*lbf", "kft.lb": "kft*lbf",
               "kft-lb": "kft*lbf", "kftlb": "kft*lbf", "kft*lbf": "kft*lbf", "klbf.ft": "kft*lbf"},
    "velocity": {"m/s": "m/s", "m/min": "m/min", "m/h": "m/h", "m/hr": "m/h", "ft/s": "ft/s", "ft/min": "ft/min",
                 "ft/h": "ft/h", "ft/hr": "ft/h", "mps": "m/s"},
    "angular_velocity": {"rpm": "rpm", "r/min": "rpm", "rev/min": "rpm", "c/min": "rpm", "1/min": "rpm",
                         "rad/s": "rad/s", "min-1": "rpm"},
    "time": {"s": "s", "sec": "s", "secs": "s", "second": "s", "seconds": "s", "min": "min", "h": "h", "hr": "h",
             "hour": "h", "ms": "ms"},
}


@dataclass(frozen=True)
class FieldLog:
    """A rig log in SI: one entry per sample, NaN where the log has a gap.

    ``bit_depth`` (m, MD), ``hook_load`` (N), optional ``time`` (s), ``hole_depth`` (m),
    ``surface_torque`` (N*m), ``block_speed`` (m/s, positive up), ``rpm`` (rad/s), ``wob`` (N)
    (None where the log has no such column). ``headers`` and ``units`` give each channel's
    column header and unit as written (for messages and for showing values in the file's
    units), ``line`` the file line of each sample (1-based).
    """

    bit_depth: np.ndarray
    hook_load: np.ndarray
    time: np.ndarray | None = None
    hole_depth: np.ndarray | None = None
    surface_torque: np.ndarray | None = None
    block_speed: np.ndarray | None = None
    rpm: np.ndarray | None = None
    wob: np.ndarray | None = None
    source: str = ""
    headers: dict = field(default_factory=dict)
    units: dict = field(default_factory=dict)
    line: np.ndarray | None = None
    item: str = "column"        # what a header is called in messages ("curve" for WITSML)

    @property
    def n(self) -> int:
        return int(self.bit_depth.size)

    def has(self, channel: str) -> bool:
        return getattr(self, channel) is not None

    def where(self, channel: str, k: int) -> str:
        """``file: column 'header', line L`` of sample ``k`` (for messages)."""
        line = int(self.line[k]) if self.line is not None else k + 1
        head = self.headers.get(channel, channel)
        return f"{Path(self.source).name or 'log'}: {self.item} {head!r}, line {line}"

    def in_file_units(self, channel: str, value: float) -> str:
        """``value`` (SI) as ``'<number> <unit>'`` in the unit the file wrote for ``channel``."""
        unit = self.units.get(channel)
        if not unit:
            return f"{value:g}"
        return f"{value / _unit_scale(unit, CHANNELS[channel][0], channel):.6g} {unit}"

    def select(self, mask: np.ndarray) -> "FieldLog":
        """The samples where ``mask`` is true."""
        mask = np.asarray(mask)
        pick = {name: getattr(self, name)[mask] for name in ("bit_depth", "hook_load", *_OPTIONAL, "line")
                if getattr(self, name) is not None}
        return replace(self, **pick)

    @classmethod
    def from_arrays(cls, bit_depth, hook_load, *, source: str = "arrays", **channels) -> "FieldLog":
        """A log from SI arrays (tests, synthetic logs); checked as a file would be."""
        arrays = {k: None if v is None else np.asarray(v, dtype=float) for k, v in channels.items()}
        bad = sorted(set(arrays) - set(_OPTIONAL))
        if bad:
            raise CaseError("FieldLog", bad, f"channels are {', '.join(_OPTIONAL)}")
        out = cls(np.asarray(bit_depth, dtype=float), np.asarray(hook_load, dtype=float), source=source,
                  headers={c: c for c in CHANNELS}, units={c: _SI_UNIT[CHANNELS[c][0]] for c in CHANNELS}, **arrays)
        _validate(out)
        return out


_OPTIONAL = ("time", "hole_depth", "surface_torque", "block_speed", "rpm", "wob")
_SI_UNIT = {"time": "s", "length": "m", "force": "N", "torque": "N*m", "velocity": "m/s",
            "angular_velocity": "rad/s"}


def _unit_scale(unit: str, kind: str, where: str) -> float:
    """SI value of one ``unit`` of ``kind``; a :class:`UnitError` naming ``where`` otherwise."""
    text = unit.strip().strip("()[]").strip()
    low = text.lower().replace(" ", "")
    if kind == "length":
        candidates = [_norm_unit(text)]
    else:
        table = _ALIASES.get(kind, {})
        candidates = [c for c in (table.get(low), text, re.sub(r"(?<=[A-Za-z])[.·-](?=[A-Za-z])", "*", text))
                      if c]
    for cand in candidates:
        try:
            return parse_quantity(f"1 {cand}", kind, where)
        except CaseError:
            continue
    try:    # the error of the unit as written
        return parse_quantity(f"1 {text}", kind, where)
    except CaseError as exc:
        raise UnitError(where, unit, exc.allowed) from None


def _token_unit(header: str) -> str | None:
    """The unit of a ``name_unit`` header as this package writes them (``hook_load_N``,
    ``bit_depth_m``; :func:`drillstring.cf.parse_header`), None when it ends with no unit token."""
    from ..cf import parse_header
    name, unit = parse_header(header)
    return unit          # None when it ends with no unit token ('rpm' is its own unit)


def _name_of(header: str) -> str:
    """The header without its unit: ``'Hook Load [klbf]'`` -> ``'hook load'``, ``'hook_load_N'`` ->
    ``'hook_load'``."""
    name = re.sub(r"[\(\[][^\)\]]*[\)\]]", "", header).strip()
    if not re.search(r"[\(\[]", header) and _token_unit(header):
        from ..cf import parse_header
        name = parse_header(header)[0]
    return re.sub(r"\s+", " ", name.lower())


def _match(names: list[str]) -> dict[str, int]:
    """Column index of each channel found among the header ``names`` (without units)."""
    index: dict[str, int] = {}
    for j, name in enumerate(names):
        for ch, (_, pattern) in CHANNELS.items():
            if ch not in index and pattern.match(name):
                index[ch] = j
                break
    if "bit_depth" not in index:
        for j, name in enumerate(names):
            if _DEPTH_FALLBACK.match(name) and j not in index.values():
                index["bit_depth"] = j
                log.info("log: column %r taken as the bit depth (no column names the bit depth)", name)
                break
    return index


def _build(path: Path, headers: list[str], units: list[str | None], columns: list[np.ndarray],
           lines: np.ndarray, *, item: str = "column", forced: dict[str, int] | None = None) -> FieldLog:
    """The log of ``columns`` (values as written) with their ``headers`` and ``units``; ``forced``:
    channels whose column is known otherwise (a WITSML log's index curve), ``item``: "column" or
    "curve" in messages."""
    names = [_name_of(h) for h in headers]
    index = _match(names)
    for ch, j in (forced or {}).items():
        if ch not in index and j not in index.values():
            index[ch] = j
    fname = path.name
    if "bit_depth" not in index:
        raise CaseError(f"{fname}: {item}s", headers, "a log needs a bit depth column: bit_depth [m] (or 'bit depth "
                                                      "(ft)', DBTM, or a plain depth/md column)")
    if "hook_load" not in index:
        raise CaseError(f"{fname}: {item}s", headers, "a log needs a hook load column: hook_load [kN] (or klbf, HKLD)")
    values, hdrs, unit_of = {}, {}, {}
    for ch, j in index.items():
        kind = CHANNELS[ch][0]
        where = f"{fname}: {item} {headers[j]!r}"
        unit = units[j]
        if not unit:
            raise UnitError(where, headers[j], f"has no unit: write it in the header ('{names[j]} [{_SI_UNIT[kind]}]') "
                                               f"or on a second header row")
        values[ch] = columns[j] * _unit_scale(unit, kind, where)
        hdrs[ch], unit_of[ch] = headers[j], unit.strip()
    out = FieldLog(values.pop("bit_depth"), values.pop("hook_load"), source=str(path), headers=hdrs, units=unit_of,
                   line=lines, item=item, **values)
    _validate(out)
    ignored = [headers[j] for j in range(len(headers)) if j not in index.values()]
    if ignored:
        log.info("log %s: %ss not used: %s", fname, item, ", ".join(ignored))
    return out


def _validate(lg: FieldLog) -> None:
    """Shapes, finite time increasing, depths >= 0 (gaps as NaN are allowed elsewhere)."""
    n = lg.n
    if n < 2:
        raise CaseError(FIELD, lg.source, "a log needs at least two samples")
    for ch in ("hook_load", *_OPTIONAL):
        a = getattr(lg, ch)
        if a is not None and a.shape != (n,):
            raise CaseError(f"{lg.source}: {ch}", a.shape, f"one value per sample ({n})")
    if lg.time is not None:
        bad = np.flatnonzero(~np.isfinite(lg.time))
        if bad.size:
            raise CaseError(lg.where("time", int(bad[0])), "empty", "every sample needs a time")
        dt = np.diff(lg.time)
        bad = np.flatnonzero(dt <= 0)
        if bad.size:
            k = int(bad[0]) + 1
            raise CaseError(lg.where("time", k), lg.in_file_units("time", float(lg.time[k])),
                            f"time must increase from sample to sample (the sample before is at "
                            f"{lg.in_file_units('time', float(lg.time[k - 1]))})")
    for ch in ("bit_depth", "hole_depth"):
        a = getattr(lg, ch)
        if a is None:
            continue
        bad = np.flatnonzero(a < 0)
        if bad.size:
            k = int(bad[0])
            raise CaseError(lg.where(ch, k), lg.in_file_units(ch, float(a[k])), "a measured depth is >= 0")
    if not np.any(np.isfinite(lg.bit_depth) & np.isfinite(lg.hook_load)):
        raise CaseError(FIELD, lg.source, "no sample has both a bit depth and a hook load")


def check_depths(lg: FieldLog, td: float, top: float = 0.0) -> None:
    """Refuse a bit (or hole) depth beyond the well's TD ``td`` (m), naming column and line."""
    for ch in ("bit_depth", "hole_depth"):
        a = getattr(lg, ch)
        if a is None:
            continue
        bad = np.flatnonzero(a > td + 1e-6)
        if bad.size:
            k = int(bad[0])
            raise CaseError(lg.where(ch, k), lg.in_file_units(ch, float(a[k])),
                            f"beyond the well's TD ({lg.in_file_units(ch, td)}; the case's well ends there)")


# ---------------------------------------------------------------- delimited text
def _read_delimited(path: Path, text: str) -> FieldLog:
    raw_lines = text.splitlines()
    numbered = [(k + 1, ln) for k, ln in enumerate(raw_lines) if ln.strip() and not ln.lstrip().startswith("#")]
    if len(numbered) < 3:
        raise CaseError(FIELD, str(path), "needs a header line and at least two samples")
    lines = [ln for _, ln in numbered]
    # 2 fields: a log may be just depth and hook load (a survey needs md, inc, azi)
    delim = _sniff(lines, 2, FIELD, str(path), "samples")
    headers = [h.strip() for h in _split(lines[0], delim)]
    units: list[str | None] = [_column_unit(h) if re.search(r"[\(\[]", h) else _token_unit(h) for h in headers]
    body = numbered[1:]
    second = [c.strip() for c in _split(body[0][1], delim)]
    if second and not any(_is_number(c) for c in second if c):
        units = [u or (second[j] if j < len(second) and second[j] else None) for j, u in enumerate(units)]
        body = body[1:]
    decimal_comma = delim == ";" and any("," in c for _, ln in body[:5] for c in _split(ln, delim))
    data = np.full((len(body), len(headers)), np.nan)
    fname = path.name
    for i, (lineno, ln) in enumerate(body):
        row = _split(ln, delim)
        if len(row) > len(headers):
            raise CaseError(f"{fname}: line {lineno}", ln[:80], f"{len(headers)} columns as in the header")
        for j, cell in enumerate(row):
            cell = cell.strip()
            if not cell:
                continue
            try:
                data[i, j] = float(cell.replace(",", ".") if decimal_comma else cell)
            except ValueError:
                raise CaseError(f"{fname}: column {headers[j]!r}, line {lineno}", cell, "expected a number") from None
    linenos = np.array([lineno for lineno, _ in body])
    return _build(path, headers, units, [data[:, j] for j in range(len(headers))], linenos)


# ---------------------------------------------------------------- LAS 2.0
def _read_las(path: Path, text: str) -> FieldLog:
    import lasio
    try:
        las = lasio.read(io.StringIO(text), ignore_header_errors=False)
    except Exception as exc:   # lasio raises many kinds on malformed files
        raise CaseError(FIELD, str(path), f"is not a readable LAS file ({type(exc).__name__}: "
                                          f"{str(exc).splitlines()[0][:100] if str(exc) else ''})") from None
    headers = [c.mnemonic for c in las.curves]
    units = [(c.unit or "").strip() or None for c in las.curves]
    cols = [np.asarray(c.data, dtype=float) for c in las.curves]
    null = las.well["NULL"].value if "NULL" in las.well else None
    if null is not None:
        cols = [np.where(c == float(null), np.nan, c) for c in cols]
    first = next((k for k, ln in enumerate(text.splitlines()) if ln.lstrip().lower().startswith("~a")), 0)
    return _build(path, headers, units, cols, np.arange(cols[0].size) + first + 2)


def read_log(path: str | Path) -> FieldLog:
    """Read a rig log (delimited text, LAS 2.0 or WITSML 1.4.1; see the module docstring) into SI arrays.

    Raises :class:`CaseError` (a :class:`UnitError` for units) naming the file, column and line.
    """
    path = Path(path)
    text = read_text_file(path, FIELD, MAX_LOG_BYTES)
    kind = data_format(path, text)
    if kind == "witsml":
        from .witsml import read_witsml_log
        return read_witsml_log(path, text)
    if kind == "las":
        return _read_las(path, text)
    return _read_delimited(path, text)
