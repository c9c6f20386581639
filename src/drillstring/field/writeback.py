"""Fitted friction factors written back into a copy of the case file.

The case file is edited as text, so its comments, units and layout stay as the user wrote
them: in each ``[[hole]]`` table of a fitted section the ``friction = …`` line is replaced (or
added under the table's header), with a comment saying where the value came from. A relative
``survey_file`` is rewritten relative to the new file's folder. The new file is then loaded
(:func:`drillstring.case.load_case`) and its factors checked, so what is written is a valid case.
"""
from __future__ import annotations

import os
import re
from pathlib import Path

from ..errors import CaseError

__all__ = ["write_case"]

_HOLE = re.compile(r"^\s*\[\[\s*hole\s*\]\]\s*(#.*)?$")
_TABLE = re.compile(r"^\s*\[")
_FRICTION = re.compile(r"^(\s*)friction\s*=\s*[^#\n]*(#.*)?$")
_SURVEY = re.compile(r"^(\s*survey_file\s*=\s*)([\"'])(.+?)\2(.*)$")


def write_case(case_file: str | Path, out: str | Path, frictions: dict[int, float], note: str = "calibrated") -> Path:
    """Copy ``case_file`` to ``out`` with ``frictions`` (``{hole index in file order: factor}``).

    Raises :class:`CaseError` when the file has its hole sections in another form than
    ``[[hole]]`` tables (an inline array), naming the file.
    """
    case_file, out = Path(case_file), Path(out)
    lines = case_file.read_text(encoding="utf-8").splitlines()
    heads = [k for k, ln in enumerate(lines) if _HOLE.match(ln)]
    if frictions and max(frictions) >= len(heads):
        raise CaseError("write-case", str(case_file), f"its hole sections are not all [[hole]] tables "
                                                      f"({len(heads)} found); write the factors by hand")
    edits: dict[int, str] = {}
    inserts: dict[int, str] = {}
    for k, value in frictions.items():
        start = heads[k]
        end = next((j for j in range(start + 1, len(lines)) if _TABLE.match(lines[j])), len(lines))
        text = f"friction = {value:.4g}   # {note}"
        found = [j for j in range(start + 1, end) if _FRICTION.match(lines[j])]
        if found:
            edits[found[0]] = _FRICTION.match(lines[found[0]]).group(1) + text
        else:
            inserts[start] = text
    rel = None
    out_lines = []
    for j, ln in enumerate(lines):
        m = _SURVEY.match(ln)
        if m and not Path(m.group(3)).is_absolute():
            rel = os.path.relpath((case_file.parent / m.group(3)).resolve(), out.parent.resolve())
            ln = f"{m.group(1)}{m.group(2)}{Path(rel).as_posix()}{m.group(2)}{m.group(4)}"
        out_lines.append(edits.get(j, ln))
        if j in inserts:
            out_lines.append(inserts[j])
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(out_lines) + "\n", encoding="utf-8")
    from ..case import load_case
    new = load_case(out)
    for k, value in frictions.items():
        got = new.hole_sections[k].friction
        if got is None or abs(got - float(f"{value:.4g}")) > 1e-12:
            raise CaseError("write-case", str(out), f"hole.{k}.friction reads {got!r} after writing {value:.4g}")
    return out
