"""Helpers shared by the CLI command modules (printing tables, output folders)."""
from __future__ import annotations

import csv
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
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return path


def default_out(case_path: Path, sub: str) -> Path:
    """Default output folder: ``out/<case folder name>/<sub>`` in the working directory."""
    return Path("out") / Path(case_path).resolve().parent.name / sub


def parse_floats(text: str, option: str) -> list[float]:
    """A comma-separated list of numbers given to a CLI ``option`` (e.g. ``"0.1,0.2,0.3"``)."""
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise CaseError(option, text, "a comma-separated list of numbers, e.g. 0.1,0.2,0.3") from None
