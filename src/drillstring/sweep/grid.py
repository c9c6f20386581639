"""Grids of a parameter study: which case fields vary, over which values, in which units.

A grid is a tuple of :class:`Axis` (one per swept field) combined either as a full product
(every combination) or zipped (the i-th values of each axis together; all of equal length).
Values are given as the user writes them (``"8 t"``, ``"60 rpm"``, ``0.25``) and are converted
by the case's own validators, so a swept field accepts exactly what the case file accepts.

Specs (``--vary FIELD=SPEC``):

* a list: ``operation.wob=4t,8t,12t``;
* a range ``START:STOP:N`` — N points from START to STOP inclusive, spaced evenly in the unit of
  START: ``operation.rpm=40rpm:120rpm:5`` is 40, 60, 80, 100, 120 rpm;
* a range ``START:STOP:STEP`` with a unit on the step: ``operation.rpm=40rpm:120rpm:20rpm``.

FIELD is a dotted path into the case as in the case file (``operation.wob``, ``mud.density``,
``hole.1.friction``, ``simulation.duration``).
"""
from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass
from typing import Any, Iterator, Sequence

from pydantic import ValidationError

from ..errors import CaseError

__all__ = ["Axis", "Grid", "GridPoint", "parse_vary", "apply_values", "field_value", "OPEN_TABLES"]

#: Case tables kept as plain dicts in the case (validated by their own models later); the
#: schema's ``Optional[dict]`` fields are added to these when the schema is first used.
OPEN_TABLES = ("simulation", "lumped", "torsion")


def _open_tables() -> tuple[str, ...]:
    from typing import Optional

    from ..case.schema import Case
    extra = tuple(n for n, f in Case.model_fields.items() if f.annotation == Optional[dict] and n not in OPEN_TABLES)
    return OPEN_TABLES + extra

_NUMBER_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


@dataclass(frozen=True)
class Axis:
    """One swept field.

    ``values``: as given to the case (strings with units or numbers); ``si``: the validated SI
    value of each (float); ``unit``: the unit the user wrote ('' for plain numbers), used for
    labels and figures; ``display``: each value in that unit.
    """

    field: str
    values: tuple
    si: tuple[float, ...]
    unit: str
    display: tuple[float, ...]

    def __len__(self) -> int:
        return len(self.values)

    @property
    def label(self) -> str:
        return f"{self.field} ({self.unit})" if self.unit else self.field


@dataclass(frozen=True)
class GridPoint:
    """One case of a grid: its index along each axis and the field values to apply."""

    index: tuple[int, ...]
    changes: dict[str, Any]


@dataclass(frozen=True)
class Grid:
    """Axes combined as a full product (default) or zipped (``zip=True``: the i-th values together)."""

    axes: tuple[Axis, ...]
    zip: bool = False

    def __post_init__(self):
        if not self.axes:
            raise CaseError("--vary", [], "give at least one field to vary, e.g. --vary operation.wob=4t,8t")
        fields = [a.field for a in self.axes]
        dup = {f for f in fields if fields.count(f) > 1}
        if dup:
            raise CaseError("--vary", sorted(dup)[0], "each field may be varied once")
        if self.zip and len({len(a) for a in self.axes}) > 1:
            raise CaseError("--zip", {a.field: len(a) for a in self.axes}, "zipped lists must have equal lengths")

    @property
    def shape(self) -> tuple[int, ...]:
        return (len(self.axes[0]),) if self.zip else tuple(len(a) for a in self.axes)

    @property
    def dims(self) -> tuple[str, ...]:
        """Dataset dimensions: the fields (product), or one ``case`` dimension (zip)."""
        return ("case",) if self.zip else tuple(a.field for a in self.axes)

    def __len__(self) -> int:
        return math.prod(self.shape)

    def points(self) -> Iterator[GridPoint]:
        if self.zip:
            for i in range(len(self.axes[0])):
                yield GridPoint((i,), {a.field: a.values[i] for a in self.axes})
        else:
            for idx in itertools.product(*(range(len(a)) for a in self.axes)):
                yield GridPoint(idx, {a.field: a.values[i] for a, i in zip(self.axes, idx)})

    def to_dict(self) -> dict:
        return {"zip": self.zip, "axes": [{"field": a.field, "values": list(a.values), "si": list(a.si),
                                           "unit": a.unit, "display": list(a.display)} for a in self.axes]}

    @classmethod
    def from_dict(cls, d: dict) -> "Grid":
        return cls(tuple(Axis(a["field"], tuple(a["values"]), tuple(a["si"]), a["unit"], tuple(a["display"]))
                         for a in d["axes"]), zip=bool(d["zip"]))

    @classmethod
    def build(cls, case, specs: dict[str, Sequence] | Sequence[str], zip: bool = False) -> "Grid":
        """A grid from ``{field: [values]}`` or from ``--vary`` strings, checked against ``case``."""
        if isinstance(specs, dict):
            axes = tuple(make_axis(case, f, list(v)) for f, v in specs.items())
        else:
            axes = tuple(parse_vary(case, s) for s in specs)
        return cls(axes, zip=zip)


# ------------------------------------------------------------------------ applying values
def _split(text: str) -> tuple[float, str] | None:
    m = _NUMBER_UNIT.match(text)
    return (float(m.group(1)), m.group(2)) if m else None


def _walk(data, parts: list[str], field: str, create: bool = False):
    """The container holding the last part of ``field`` in the dumped case (raises CaseError)."""
    target = data
    open_ = parts[0] in _open_tables()
    for p in parts[:-1]:
        try:
            if isinstance(target, list):
                target = target[int(p)]
            else:
                if target.get(p) is None and create and open_:   # a sub-table of an open table
                    target[p] = {}
                target = target[p]
        except (KeyError, IndexError, ValueError, TypeError, AttributeError):
            raise CaseError("--vary", field, f"not a field of the case ('{p}' not found); give a dotted path "
                            "as in the case file, e.g. operation.wob, operation.rpm, hole.0.friction") from None
    if not isinstance(target, (dict, list)):
        raise CaseError("--vary", field, "not a field of the case (its parent is a value, not a table)")
    last = parts[-1]
    if isinstance(target, list):
        try:
            target[int(last)]
        except (ValueError, IndexError):
            raise CaseError("--vary", field, f"no item {last!r} in that list") from None
    elif last not in target and not open_:
        raise CaseError("--vary", field, "not a field of the case (check the spelling; see docs/case-file.md)")
    return target, last


def apply_values(case, changes: dict[str, Any]):
    """A new validated case with the dotted fields of ``changes`` set (values as in a case file).

    Unknown fields and unacceptable values raise :class:`CaseError` naming the field and value.
    """
    data = case.model_dump(by_alias=True)
    for field, value in changes.items():
        target, last = _walk(data, field.split("."), field, create=True)
        if isinstance(target, list):
            target[int(last)] = value
        else:
            target[last] = value
    from ..case.schema import Case  # the schema imports string/ and well/: keep grid importable alone
    try:
        return Case.model_validate(data, context={"base_dir": str(case._base_dir)})
    except ValidationError as exc:
        err = exc.errors(include_url=False)[0]
        ctx = (err.get("ctx") or {}).get("error")
        msg = ctx.allowed if isinstance(ctx, CaseError) else err["msg"].removeprefix("Value error, ")
        where = ".".join(str(p) for p in err["loc"])
        raise CaseError(", ".join(changes), list(changes.values()) if len(changes) > 1 else next(iter(changes.values())),
                        f"{msg} (at {where})") from None
    except CaseError as exc:
        raise CaseError(exc.field, exc.value, f"{exc.allowed} (with {changes})") from None


def field_value(case, field: str) -> float:
    """The validated SI value of a swept field of ``case`` (the open tables through their models)."""
    parts = field.split(".")
    if parts[0] == "simulation" and case.model == "fem":
        from ..transient.spec import simulation_spec
        data = simulation_spec(case).model_dump()
        parts = parts[1:]
    else:
        data = case.model_dump(by_alias=True)
    target, last = _walk(data, parts, field)
    v = target[int(last)] if isinstance(target, list) else target.get(last)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return _number_or_nan(v)
    return float(v)


def _number_or_nan(v) -> float:
    """SI value of a raw open-table entry: a number, or text with a unit of any known kind."""
    if isinstance(v, str):
        s = _split(v)
        if s is not None and not s[1]:
            return s[0]
        from ..errors import UnitError
        from ..units import DIMENSIONS, parse_quantity
        for kind in DIMENSIONS:   # the unit's dimension picks the kind; SI is the same whichever matches
            try:
                return parse_quantity(v, kind)
            except UnitError:
                continue
    return float("nan")


# ------------------------------------------------------------------------ axes
def make_axis(case, field: str, values: Sequence) -> Axis:
    """An axis from values as a case file writes them; each is validated on ``case``."""
    if not values:
        raise CaseError("--vary", field, "give at least one value")
    values = tuple(v.strip() if isinstance(v, str) else v for v in values)
    si = tuple(field_value(apply_values(case, {field: v}), field) for v in values)
    unit = ""
    display = si
    first = values[0]
    if isinstance(first, str) and (s := _split(first)) is not None and s[1]:
        unit = s[1]
        factor = _unit_factor(case, field, first, si[0], s[0])
        display = tuple(x / factor for x in si)
    return Axis(field, values, si, unit, display)


def _unit_factor(case, field, text, si, magnitude) -> float:
    """SI value of one unit of ``text``'s unit (from the case's own conversion)."""
    if magnitude != 0 and si != 0 and math.isfinite(si):
        return si / magnitude
    unit = _split(text)[1]
    one = field_value(apply_values(case, {field: f"1 {unit}"}), field)
    return one if one else 1.0


def parse_vary(case, spec: str) -> Axis:
    """An :class:`Axis` from ``FIELD=SPEC`` (a list ``a,b,c`` or a range ``START:STOP:N|STEP``)."""
    if "=" not in spec:
        raise CaseError("--vary", spec, "FIELD=VALUES, e.g. operation.wob=4t,8t,12t or operation.rpm=40rpm:120rpm:5")
    field, rhs = (s.strip() for s in spec.split("=", 1))
    if not field or not rhs:
        raise CaseError("--vary", spec, "FIELD=VALUES with a field and at least one value")
    if ":" in rhs:
        return _range_axis(case, field, rhs, spec)
    return make_axis(case, field, [_plain(v) for v in rhs.split(",") if v.strip()])


def _plain(text: str):
    """A bare number stays a number (SI, as in a case file); anything else is passed as text."""
    s = _split(text)
    return s[0] if s is not None and not s[1] else text.strip()


def _range_axis(case, field: str, rhs: str, spec: str) -> Axis:
    parts = [p.strip() for p in rhs.split(":")]
    if len(parts) != 3 or not all(parts):
        raise CaseError("--vary", spec, "a range is START:STOP:N (N points) or START:STOP:STEP (a step with its unit)")
    start, stop, third = parts
    s0, s1 = _split(start), _split(stop)
    if s0 is None or s1 is None:
        raise CaseError("--vary", spec, "START and STOP must be numbers with units, e.g. 40rpm:120rpm:5")
    unit = s0[1] or s1[1]
    a, b = s0[0], s1[0]
    if s1[1] and s1[1] != unit:  # STOP in another unit: convert it to START's
        b_si = field_value(apply_values(case, {field: stop}), field)
        b = b_si / field_value(apply_values(case, {field: f"1 {unit}"}), field)
    st = _split(third)
    if st is None:
        raise CaseError("--vary", spec, "the third part is a point count (5) or a step with its unit (20rpm)")
    if not st[1] and float(st[0]).is_integer() and "." not in third:
        n = int(st[0])
        if n < 1:
            raise CaseError("--vary", spec, "the point count must be ≥ 1")
        mags = [a] if n == 1 else [a + (b - a) * k / (n - 1) for k in range(n)]
    else:
        step = st[0]
        if st[1] and st[1] != unit:
            raise CaseError("--vary", spec, f"the step must be in the unit of START ({unit or 'no unit'})")
        if step == 0 or (b - a) / step < 0:
            raise CaseError("--vary", spec, "the step must be non-zero and go from START towards STOP")
        n = int(math.floor((b - a) / step + 1e-9)) + 1
        mags = [a + k * step for k in range(n)]
    values = [f"{_fmt(m)} {unit}" if unit else float(_fmt(m)) for m in mags]
    return make_axis(case, field, values)


def _fmt(x: float) -> str:
    """Shortest text for a range value (12 significant digits remove linspace's round-off)."""
    return f"{x:.12g}"
