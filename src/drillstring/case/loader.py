"""Read a case from TOML, converting pydantic's errors into :class:`CaseError`."""
from __future__ import annotations

import tomllib
from pathlib import Path
from pydantic import ValidationError

from ..errors import CaseError
from .pydantic_errors import from_validation_error as _from_validation_error
from .schema import Case

__all__ = ["load_case", "case_from_dict"]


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
