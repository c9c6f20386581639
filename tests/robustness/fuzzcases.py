"""Mutations of the bundled example cases, and the check every mutation must pass.

A mutation is a list of operations on the case's TOML table: set a leaf to a value (numbers with
NaN/inf/huge/negative/zero, strings with and without units, odd text, booleans, lists, tables),
delete a key, add an unknown key, or swap a quantity's unit. :func:`check` loads the mutated
case and, if it is accepted, runs the cheap analyses (trajectory, hole, string, mesh, soft-string
torque and drag, the model's own table); it raises AssertionError when anything other than the
package's typed errors comes out, or when an accepted case gives a NaN/inf result.
"""
from __future__ import annotations

import copy
import json
import math
import tomllib
from pathlib import Path

import numpy as np

from drillstring.case import case_from_dict
from drillstring.errors import DrillstringError

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted(p.parent.name for p in (ROOT / "examples").glob("*/case.toml"))
CORPUS = Path(__file__).parent / "corpus"


def example(name: str) -> tuple[dict, Path]:
    folder = ROOT / "examples" / name
    return tomllib.loads((folder / "case.toml").read_text(encoding="utf-8")), folder


def leaves(d, path=()):
    """Every (path, value) of a nested dict/list, tables and arrays included."""
    out = []
    if isinstance(d, dict):
        for k, v in d.items():
            out.append((path + (k,), v))
            out += leaves(v, path + (k,))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            out.append((path + (i,), v))
            out += leaves(v, path + (i,))
    return out


def _parent(d, path):
    for p in path[:-1]:
        d = d[p]
    return d


def apply(data: dict, ops: list) -> dict:
    """The case table with the operations applied (a copy). An op is
    ``["set", path, value]``, ``["del", path]``, ``["add", path, key, value]`` or
    ``["unit", path, unit]`` (the number kept, the unit replaced)."""
    d = copy.deepcopy(data)
    for op in ops:
        kind, path = op[0], tuple(op[1])
        try:
            parent = _parent(d, path) if path else None
        except (KeyError, IndexError, TypeError):
            continue
        if kind == "set":
            if not path:
                continue
            try:
                parent[path[-1]] = op[2]
            except (IndexError, TypeError):
                pass
        elif kind == "del":
            try:
                del parent[path[-1]]
            except (KeyError, IndexError, TypeError):
                pass
        elif kind == "add":
            target = d
            try:
                for p in path:
                    target = target[p]
            except (KeyError, IndexError, TypeError):
                continue
            if isinstance(target, dict):
                target[op[2]] = op[3]
        elif kind == "unit":
            try:
                v = parent[path[-1]]
            except (KeyError, IndexError, TypeError):
                continue
            if isinstance(v, str) and v.strip() and (v.strip()[0].isdigit() or v.strip()[0] in "-+."):
                number = v.split()[0] if " " in v.strip() else v
                parent[path[-1]] = f"{number} {op[2]}"
    return d


def _finite_result(res) -> None:
    for name, lc in res.cases.items():
        if lc.lockup:
            continue
        for arr_name in ("force", "torque", "normal"):
            arr = np.asarray(getattr(lc, arr_name), float)
            assert np.all(np.isfinite(arr)), f"tnd {name}.{arr_name} not finite for an accepted case"


def check(name: str, ops: list) -> str:
    """Load the mutated example and run the cheap analyses; 'refused' or 'accepted'."""
    from drillstring.lumped.from_case import lumped_from_case
    from drillstring.mesh import build_mesh
    from drillstring.tnd import evaluate_case
    from drillstring.torsion.spec import torsion_spec
    from drillstring.transient.spec import simulation_spec

    data, folder = example(name)
    mutated = apply(data, ops)
    try:
        case = case_from_dict(mutated, base_dir=folder, file=str(folder / "case.toml"))
        traj = case.trajectory()
        assert np.all(np.isfinite(traj.xyz)), "trajectory not finite for an accepted case"
        case.hole()
        case.drillstring()
        mesh = build_mesh(case)
        assert np.all(np.isfinite(mesh.node_xyz)), "mesh not finite"
        if case.model == "lumped":
            lumped_from_case(case)
        elif case.model == "torsion":
            torsion_spec(case)
        elif case.simulation is not None:
            simulation_spec(case)
        _finite_result(evaluate_case(case, spacing=10.0))
    except DrillstringError as exc:
        assert len(str(exc)) < 2000, f"message of {len(str(exc))} characters"
        return "refused"
    return "accepted"


def corpus() -> list[dict]:
    """The crashers found so far (and the issue's own examples), one JSON file each."""
    return [json.loads(p.read_text()) | {"id": p.stem} for p in sorted(CORPUS.glob("*.json"))]


def finite(x: float) -> bool:
    return isinstance(x, float) and math.isfinite(x)
