"""Read a case from TOML, converting pydantic's errors into :class:`CaseError`."""
from __future__ import annotations

import tomllib
from pathlib import Path
from pydantic import ValidationError

from ..errors import CaseError
from ..files import read_regular_file
from .pydantic_errors import from_validation_error as _from_validation_error
from .schema import Case

__all__ = ["load_case", "case_from_dict"]

#: Largest case file read (bytes): a case is a few kB; a long survey belongs in a survey file.
MAX_CASE_BYTES = 64 * 2 ** 20


def case_from_dict(data: dict, base_dir: str | Path = ".", file: str | None = None) -> Case:
    """Validate a case from a plain dict (as read from TOML)."""
    try:
        # user_file: a bare number for rpm or a dogleg rate in a file is warned (SI is unlikely meant)
        case = Case.model_validate(data, context={"base_dir": str(base_dir), "user_file": file is not None})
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
    raw = read_regular_file(path, "case file", MAX_CASE_BYTES)
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise CaseError("toml", str(path), f"is not valid TOML ({str(exc)[:200]})", file=str(path)) from None
    except RecursionError:
        raise CaseError("toml", str(path), "is nested too deeply to be a case file", file=str(path)) from None
    return case_from_dict(data, base_dir=path.parent, file=str(path))
