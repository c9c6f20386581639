"""Seed 000 (Jinqian 511-7-H1) trends in soft-string form: drag vs build rate and friction.

The full study with figures is examples/jinqian_511_7_h1/study_tnd.py; this is its short version.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drillstring.case import load_case
from drillstring.tnd import evaluate_case

CASE = Path(__file__).resolve().parents[2] / "examples" / "jinqian_511_7_h1" / "case.toml"
DEG30 = np.radians(1.0) / 30.0


@pytest.fixture(scope="module")
def case():
    return load_case(CASE)


def test_drag_grows_with_build_rate(case):
    k = next(i for i, s in enumerate(case.well.plan.segment) if s.kind == "build")
    drags = []
    for rate in (1, 4, 7, 10, 12):
        res = evaluate_case(case.replace(**{f"well.plan.segment.{k}.build_rate": rate * DEG30}), spacing=5.0)
        drags.append([res.drag("pick_up"), res.drag("slack_off"), res.wall_friction("rotating_off_bottom")])
    drags = np.array(drags)
    assert np.all(np.diff(drags, axis=0) > 0), drags   # paper 4.2: friction rises with curvature


def test_drag_grows_faster_than_friction(case):
    mus = np.array([0.2, 0.3, 0.4, 0.5])
    d = np.array([[evaluate_case(case, friction=m, spacing=5.0).drag(n) for n in ("pick_up", "slack_off")]
                  for m in mus])
    inc = np.diff(d, axis=0)
    assert np.all(inc > 0)
    assert np.all(np.diff(inc, axis=0) > 0)   # paper 4.3: "the increase is getting larger" (capstan effect)
