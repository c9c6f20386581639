"""Where the commands write, and how their tables are written.

Default outputs go to ``out/<case-name>/<analysis>/`` in the working directory, ``case-name``
being the case's ``name`` made into a folder name (``Jinqian 511-7-H1`` -> ``jinqian-511-7-h1``).
The case folder holds a marker (:data:`MARKER`) naming the case file whose results it holds; a
run of another case file into the same folder is refused, never written over silently.

CSV tables: one header style, ``name_unit`` (:func:`drillstring.cf.header`), floats rounded to
:data:`drillstring.cf.CSV_DIGITS` significant digits.
"""
from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Sequence

from ..cf import write_rows
from ..errors import CaseError

__all__ = ["case_folder", "default_out", "claim", "write_csv", "MARKER"]

MARKER = ".drillstring-case.json"


def case_folder(case) -> str:
    """The case's ``name`` as a folder name: lower case, runs of other characters as ``-``."""
    slug = re.sub(r"[^a-z0-9._]+", "-", str(case.name).lower()).strip("-.")
    return slug or "case"


def default_out(case, sub: str, root: Path = Path("out")) -> Path:
    """``out/<case-name>/<sub>``, claimed for ``case`` (see :func:`claim`)."""
    folder = Path(root) / case_folder(case)
    claim(folder, case)
    (folder / sub).mkdir(parents=True, exist_ok=True)
    return folder / sub


def claim(folder: Path, case) -> None:
    """Mark ``folder`` as holding the results of ``case``'s file; refuse another case's folder."""
    folder = Path(folder)
    src = str(Path(case.source).resolve()) if getattr(case, "source", None) else ""
    marker = folder / MARKER
    if marker.exists():
        try:
            held = json.loads(marker.read_text()).get("case_file", "")
        except (OSError, ValueError):
            held = ""
        if held and src and held != src:
            raise CaseError("--out", str(folder), f"holds the results of another case file ({held}); "
                                                  "give --out another folder or remove it")
    folder.mkdir(parents=True, exist_ok=True)
    marker.write_text(json.dumps({"case_file": src, "case_name": str(case.name)}))


def write_csv(path: Path, rows: Sequence[dict]) -> Path:
    """Write dict rows whose keys are the headers (``name_unit``); floats rounded to
    :data:`drillstring.cf.CSV_DIGITS` significant digits."""
    rows = list(rows)
    heads = list(rows[0]) if rows else []
    return write_rows(path, heads, ([r.get(h) for h in heads] for r in rows))
