"""The compiled multi-load-case T&D and its per-grid caches give what the equations give.

The kernel (:func:`drillstring.tnd.softstring.integrate_cases`: one compiled call for every
load case, grid geometry computed once) is checked against a plain-Python transcription of the
recursion in the softstring module docstring on every bundled case; the caches (a case's stations,
a grid's geometry and buckling limits) must not change a result. benchmarks/bench_tnd.py prints
the timings.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from drillstring.case import load_case
from drillstring.errors import DrillstringError
from drillstring.tnd import evaluate, evaluate_case
from drillstring.tnd.adapter import case_load_cases, case_stations
from drillstring.tnd.buckling import limits

ROOT = Path(__file__).resolve().parents[2]
CASES = sorted(ROOT.glob("examples/*/case.toml"))


def reference_march(model, case, helical_limit):
    """The module docstring's recursion, element by element in Python (no shared code)."""
    n = model.md.size
    force, torque = np.empty(n), np.empty(n)
    normal = np.empty(n - 1)
    force[-1], torque[-1] = -case.wob, case.tob
    for k in range(n - 2, -1, -1):
        tu, tl = model.tangent[k], model.tangent[k + 1]
        d = tl - tu
        chord = math.sqrt(d @ d)
        beta = 2.0 * math.asin(min(0.5 * chord, 1.0)) if chord > 1e-14 else 0.0
        b = d / chord if chord > 1e-14 else np.zeros(3)
        t = (tu + tl) / np.linalg.norm(tu + tl)
        seg = model.md[k + 1] - model.md[k]
        wk = model.w[k] * seg
        fl = force[k + 1]
        nk = np.linalg.norm(fl * beta * b + wk * (np.array([0.0, 0.0, 1.0]) - t[2] * t))
        if -fl > helical_limit[k]:        # Mitchell's helical wall force
            nk += max(model.clearance[k], 0.0) * fl * fl / (4.0 * model.ei[k]) * seg
        normal[k] = nk
        vt = case.rpm * model.r_torque[k]
        speed = math.hypot(case.hook_speed, vt)
        s_ax, c_tq = (case.hook_speed / speed, vt / speed) if speed > 0 else (0.0, 0.0)
        force[k] = fl + model.w[k] * (model.tvd[k + 1] - model.tvd[k]) + s_ax * model.mu[k] * nk
        torque[k] = torque[k + 1] + c_tq * model.mu[k] * nk * model.r_torque[k]
    return force, torque, normal


@pytest.mark.parametrize("path", CASES, ids=[p.parent.name for p in CASES])
def test_compiled_load_cases_equal_the_equations(path):
    case = load_case(path)
    try:
        model = case_stations(case, spacing=30.0)
        cases = case_load_cases(case)
        res = evaluate(model, cases, check_wob=False)
    except DrillstringError as exc:       # a case the soft-string model refuses (e.g. no string)
        pytest.skip(str(exc))
    hel = limits(model.ei, model.w, model.inc_mid, model.clearance, model.build).helical
    for lc in cases:
        force, torque, normal = reference_march(model, lc, hel)
        r = res[lc.name]
        # 1e-12 of the largest value: round-off of a ~200-term sum in a different order
        # (the Python reference forms the vectors differently), nothing else
        for got, want in ((r.force, force), (r.torque, torque), (r.normal, normal)):
            scale = max(np.max(np.abs(want)), 1.0)
            assert np.max(np.abs(got - want)) <= 1e-12 * scale, (path.parent.name, lc.name)


def test_a_case_is_evaluated_from_its_cached_grid_with_identical_results():
    case = load_case(ROOT / "examples" / "jinqian_511_7_h1" / "case.toml")
    first = evaluate_case(case, spacing=30.0)
    again = evaluate_case(case, spacing=30.0)
    fresh = evaluate(case_stations(case, spacing=30.0), case_load_cases(case),
                     attrs=dict(first.attrs))    # a grid built anew, nothing cached
    for name in first.names:
        for k in ("force", "torque", "normal", "helical_extra", "buckling"):
            assert np.array_equal(getattr(again[name], k), getattr(first[name], k))
            assert np.array_equal(getattr(fresh[name], k), getattr(first[name], k))
    assert again.md is first.md                   # the same grid, not rebuilt
    with pytest.raises(ValueError):               # shared by every result of the case: read-only
        first.md[0] = 1.0
    # another spacing, a bit depth or a friction is another grid or another result
    assert evaluate_case(case, spacing=10.0).md.size > first.md.size
    shallow = evaluate_case(case, spacing=30.0, bit_depth=0.5 * case.td)
    assert shallow.md[-1] == pytest.approx(0.5 * case.td)
    wet = evaluate_case(case, spacing=30.0, friction=0.4)
    assert wet["pick_up"].hook_load > first["pick_up"].hook_load


def test_with_friction_keeps_the_grid_geometry_and_changes_only_the_friction():
    case = load_case(ROOT / "examples" / "jinqian_511_7_h1" / "case.toml")
    model = case_stations(case, spacing=30.0)
    cases = case_load_cases(case)
    base = evaluate(model, cases)
    other = model.with_friction(0.1)
    assert other.kernel_geometry is model.kernel_geometry and other.derived is model.derived
    res = evaluate(other, cases)
    ref = evaluate(case_stations(case, spacing=30.0).with_friction(0.1), cases)
    for name in res.names:
        assert np.array_equal(res[name].force, ref[name].force)
    assert res["pick_up"].hook_load < base["pick_up"].hook_load
