"""The adapter from a Case (foundation API of docs/CONTRACT.md) to the torsional model."""
from pathlib import Path

import numpy as np
import pytest

from drillstring.case import load_case
from drillstring.torsion import ImposedSpeed, SoftStringFriction, model_from_case, simulate
from drillstring.torsion.analysis import breakoff_torque_estimate

CASE = Path(__file__).parents[2] / "examples" / "jinqian_511_7_h1" / "case.toml"


@pytest.fixture(scope="module")
def case():
    return load_case(CASE)


def test_nodes_properties_and_friction_follow_the_case(case):
    m = model_from_case(case, SoftStringFriction(f_rat=0.7), max_element=20.0)
    ds = case.drillstring()
    md = m.string.node_md + ds.top_md
    assert md[-1] == pytest.approx(ds.bit_md)
    assert np.all(np.diff(md) <= 20.0 + 1e-9)
    for b in ds.boundaries:                                  # every component end is a node
        assert np.min(np.abs(md - b)) < 1e-6
    # tau_m from the case's own properties on a fine grid (midpoints of 0.05 m cells)
    x = np.arange(ds.top_md, ds.bit_md, 0.05) + 0.025
    p = ds.at(x)
    mu = case.hole().at(x).friction
    inc = case.trajectory().at(x).inc
    ref = np.sum(mu * case.g * np.sin(inc) * p.rho * p.area * p.od / 2) * 0.05
    # the model takes inclination as the mean of its element's end nodes (<= 20 m apart):
    # a second-order error in the curvature of sin(inc) along the build, ~1e-4 here
    assert breakoff_torque_estimate(m.string) == pytest.approx(ref, rel=1e-3)
    assert isinstance(m.top, ImposedSpeed)
    assert m.top.ramp.target == pytest.approx(case.operation.rpm)


def test_short_run_of_the_case(case):
    m = model_from_case(case, max_element=50.0)
    r = simulate(m, 3.0, 0.01)
    assert np.all(np.isfinite(r.surface_torque))
    # the surface follows the imposed ramp exactly
    assert r.top_speed[-1] == pytest.approx(case.operation.rpm * (1 - np.exp(-3.0)), rel=1e-12)
