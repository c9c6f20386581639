"""Typed errors raised for bad input.

Every error that comes from what a user wrote names where it came from (file), which field,
the value found and what is allowed, so the CLI can print one clear line and exit non-zero.
"""
from __future__ import annotations

#: Longest rendering of a user's value in a message (a 50 MB description or a 400-digit number
#: is shown by its start and its length, not echoed whole).
MAX_VALUE_CHARS = 80


class _Missing:
    """The value of a required field that is not there (the message names only the field)."""

    def __repr__(self) -> str:
        return "(missing)"


MISSING = _Missing()


def show_value(value: object) -> str:
    """``repr(value)``, shortened to :data:`MAX_VALUE_CHARS` with the full length said."""
    text = repr(value)
    if len(text) > MAX_VALUE_CHARS:
        text = f"{text[:MAX_VALUE_CHARS - 20]}… ({len(text)} characters)"
    return text


class DrillstringError(Exception):
    """Base class of every error this package raises on purpose."""


class CaseError(DrillstringError, ValueError):
    """A value in a case (file or Python object) is not acceptable.

    Parameters
    ----------
    field:
        Dotted path of the offending field, e.g. ``string.components[2].od``.
    value:
        The value as the user gave it.
    allowed:
        Human-readable statement of what is allowed.
    file:
        The case file, when the case came from a file.
    """

    def __init__(self, field: str, value: object, allowed: str, file: str | None = None):
        self.field = field
        self.value = value
        self.allowed = allowed
        self.file = file
        super().__init__(self._message())

    def _message(self) -> str:
        where = f"{self.file}: " if self.file else ""
        if self.value is MISSING:
            return f"{where}{self.field}: {self.allowed}"
        return f"{where}{self.field} = {show_value(self.value)}: {self.allowed}"

    def with_file(self, file: str) -> "CaseError":
        """Return a copy that names the file the case was read from."""
        return type(self)(self.field, self.value, self.allowed, file=file)


class UnitError(CaseError):
    """A quantity whose unit is unknown or of the wrong dimension."""


class ConvergenceError(DrillstringError, RuntimeError):
    """An iterative solver did not converge; carries what it knows for diagnosis."""
