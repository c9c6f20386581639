"""Pydantic's validation errors as one :class:`~drillstring.errors.CaseError` (file, field, value, what is allowed).

Shared by :func:`drillstring.case.load_case` and :meth:`drillstring.case.Case.replace`.
"""
from __future__ import annotations

import re
from typing import Any

from pydantic import ValidationError

from ..errors import MISSING, CaseError
from .limits import in_user_units

__all__ = ["from_validation_error"]


def _loc(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _lookup(data: Any, loc: tuple) -> Any:
    for part in loc:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return None
    return data


def _parse_loc(field: str) -> tuple:
    """``"hole[0].diameter"`` → ``("hole", 0, "diameter")`` (the TOML keys)."""
    out: list = []
    for part in field.split("."):
        for m in re.finditer(r"([^\[\]]+)|\[(\d+)\]", part):
            out.append(m.group(1) if m.group(1) is not None else int(m.group(2)))
    return tuple(out)


def from_validation_error(exc: ValidationError, data: dict, file: str | None) -> CaseError:
    err = exc.errors(include_url=False)[0]
    ctx_err = (err.get("ctx") or {}).get("error")
    loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and p.startswith("function-")))
    # union members appear in loc (e.g. 'float', "literal['fill']"): drop them for the path
    loc = tuple(p for p in loc if not (isinstance(p, str) and (p in ("float", "int", "str") or p.startswith("literal["))))
    field = _loc(loc) or "case"
    value = _lookup(data, loc)
    if isinstance(ctx_err, CaseError):
        # raised inside a validator: a field's unit error carries the bare field name (the
        # location gives the full path); a whole-case check carries its own full path
        if not loc:
            # a whole-case check; a limit (case.limits) is restated with the value as written
            return in_user_units(ctx_err.with_file(file) if file else ctx_err,
                                 _lookup(data, _parse_loc(ctx_err.field)))
        elif str(loc[-1]) != ctx_err.field:
            field = f"{field}.{ctx_err.field}"
        return CaseError(field, ctx_err.value, ctx_err.allowed, file=file)
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if err["type"] == "extra_forbidden":
        msg = "unknown field (check the spelling; see the case-file reference in README.md)"
    elif err["type"] == "missing":
        # name the field only: pydantic's input here is the whole enclosing table
        return CaseError(field, MISSING, "required field is missing", file=file)
    return CaseError(field, value if value is not None else err.get("input"), msg, file=file)
