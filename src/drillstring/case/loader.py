"""Read a case from TOML, converting pydantic's errors into :class:`CaseError`."""
from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from ..errors import CaseError
from .schema import Case

__all__ = ["load_case", "case_from_dict"]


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


def _from_validation_error(exc: ValidationError, data: dict, file: str | None) -> CaseError:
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
            field = ctx_err.field
        elif str(loc[-1]) != ctx_err.field:
            field = f"{field}.{ctx_err.field}"
        return CaseError(field, ctx_err.value, ctx_err.allowed, file=file)
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if err["type"] == "extra_forbidden":
        msg = "unknown field (check the spelling; see the case-file reference in README.md)"
    elif err["type"] == "missing":
        msg = "required field is missing"
        value = None
    return CaseError(field, value if value is not None else err.get("input"), msg, file=file)


def case_from_dict(data: dict, base_dir: str | Path = ".", file: str | None = None) -> Case:
    """Validate a case from a plain dict (as read from TOML)."""
    try:
        case = Case.model_validate(data, context={"base_dir": str(base_dir)})
    except ValidationError as exc:
        raise _from_validation_error(exc, data, file) from None
    except CaseError as exc:
        raise exc.with_file(file) if file else exc
    return case


def load_case(path: str | Path) -> Case:
    """Read and validate the case file at ``path``.

    Relative paths inside the case (``well.survey_file``) are relative to the case file.
    Raises :class:`CaseError` naming the file, the field, the value and what is allowed.
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise CaseError("case file", str(path), f"cannot be read ({exc.strerror})") from None
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise CaseError("toml", str(path), f"is not valid TOML ({exc})", file=str(path)) from None
    return case_from_dict(data, base_dir=path.parent, file=str(path))
