"""Helpers shared by the CLI command modules (printing tables, output folders)."""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

from rich.console import Console
from rich.markup import escape
from rich.table import Table

from ..errors import CaseError

console = Console(width=None if Console().is_terminal else 160)


def print_table(title: str, rows: Sequence[dict], floatfmt: str = "{:.2f}") -> None:
    """Print dict rows as a rich table (floats formatted with ``floatfmt``)."""
    if not rows:
        return
    table = Table(title=escape(title), show_lines=False)   # titles carry case names: not markup
    for key in rows[0]:
        table.add_column(str(key), justify="right")
    for r in rows:
        table.add_row(*[floatfmt.format(v) if isinstance(v, float) else escape(str(v)) for v in r.values()])
    console.print(table)


def write_csv(path: Path, rows: Sequence[dict]) -> Path:
    """Write dict rows as CSV (keys are the headers, ``name_unit``; floats to 6 significant
    digits): :func:`drillstring.commands._files.write_csv`."""
    from ._files import write_csv as _write
    return _write(path, rows)


def default_out(case_or_path, sub: str) -> Path:
    """Default output folder ``out/<case-name>/<sub>`` of a case (or of the case file at a path),
    claimed for that case file: :func:`drillstring.commands._files.default_out`."""
    from ._files import default_out as _default
    case = case_or_path
    if not hasattr(case, "name") or isinstance(case, Path):
        from ..case import load_case
        case = load_case(case_or_path)
    return _default(case, sub)


def parse_floats(text: str, option: str) -> list[float]:
    """A comma-separated list of numbers given to a CLI ``option`` (e.g. ``"0.1,0.2,0.3"``)."""
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise CaseError(option, text, "a comma-separated list of numbers, e.g. 0.1,0.2,0.3") from None
