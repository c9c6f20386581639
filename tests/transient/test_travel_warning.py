"""The transient FE's travel range (issue 17, drillstring.transient.travel).

The FE's nodes move along tangents fixed in space, so a string travelling u along a build of
curvature κ sees spurious kinks of u·κ at the kick-off and the end of the build and its hook
load drifts with the distance travelled (examples/jinqian_511_7_h1/README.md § 1, "Hook-load
creep with travel"). The set-up warns past u·κ_max = KINK_LIMIT; these tests check the
curvature it reads, when it warns, and that the limit still marks ~1 % of the drag on a small
well (a fix of the kinematics makes the last test fail: then retire the warning).
"""
from __future__ import annotations

import logging

import numpy as np
import pytest
import xarray as xr

from drillstring.tnd import evaluate_case
from drillstring.transient import run_transient
from drillstring.transient.build import mesh_of
from drillstring.transient.spec import simulation_spec
from drillstring.transient.travel import KINK_LIMIT, max_curvature, planned_speed, warn_long_travel

from transient_cases import short_well

DEG30 = np.pi / 180 / 30   # rad/m per °/30 m
SIM = {"run": "tripping_out", "duration": "1 s", "unbalance": None, "top_drive": {"rpm": 0.0}}


def test_max_curvature_is_the_build_rate():
    case = short_well(SIM)
    # the mesh's node frames lie on the minimum-curvature arc: exact up to rounding
    assert max_curvature(mesh_of(case).node_frames, mesh_of(case).node_md) == pytest.approx(8 * DEG30, rel=1e-6)


def test_warns_past_the_travel_limit_only(caplog):
    limit = KINK_LIMIT / (8 * DEG30)          # 0.64 m in the 8 °/30 m build
    mesh = mesh_of(short_well(SIM))
    for duration, warns in ((0.9 * limit / 0.3, False), (1.1 * limit / 0.3, True)):
        case = short_well(dict(SIM, duration=f"{duration} s"))
        spec = simulation_spec(case)
        assert planned_speed(spec) == pytest.approx(0.3)   # the default trip speed
        caplog.clear()
        with caplog.at_level(logging.WARNING, logger="drillstring.transient.travel"):
            assert warn_long_travel(mesh, spec) == pytest.approx(limit, rel=1e-6)
        assert any("travels" in r.getMessage() for r in caplog.records) is warns
    # a hook-load drilling run travels at the rock's ROP
    spec = simulation_spec(short_well(dict(SIM, run="drilling", axial={"top": "hook_load"},
                                           bit={"rop": "0.05 m/s"})))
    assert planned_speed(spec) == pytest.approx(0.05)


def test_the_limit_marks_one_percent_of_the_drag(tmp_path):
    """Tripping out over the limit's travel, the FE hook load drifts by at most ~1 % of the
    tripping drag (study_travel.py: 1 % of the drag at u·κ = 0.0033–0.0059 rad in five wells; the
    soft string of the same material string, shifted, changes by < 0.1 %): the warning's limit
    still describes the model."""
    case = short_well(SIM)
    limit = KINK_LIMIT / (8 * DEG30)
    speed = 0.6     # m/s; the drift follows distance, not time (here 318 N/m at 0.3 m/s, 322 at 0.6)
    dur = 0.15 + limit / speed
    path = run_transient(short_well(dict(SIM, duration=f"{dur} s", axial={"hook_speed": f"{speed} m/s"})),
                         tmp_path / "out.nc")
    r = evaluate_case(case)
    drag = r["pick_up"].hook_load - r["rotating_off_bottom"].hook_load   # soft string's (the FE's: 11 % more)
    with xr.open_dataset(path) as ds:
        t, h = ds["time"].values, ds["hook_load"].values
    m = t >= 0.15          # past the start's settling
    drift = np.polyfit(t[m], h[m], 1)[0] / speed * limit     # N over the limit's travel
    # measured 1.0 % here; 0.3–1.5 %: the five wells' spread about the rounded-down limit
    assert 0.003 * drag < drift < 0.015 * drag, (drift, drag)
