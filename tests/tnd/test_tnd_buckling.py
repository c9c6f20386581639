"""Validation README section 3 (buckling onset) and properties of the limits along a well."""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.tnd import buckling as bk
from drillstring.tnd.analysis import evaluate
from drillstring.tnd.loadcases import LoadCase
from drillstring.tnd.stations import StationModel

# README section 3: 5 in x 4.276 in pipe, E = 207 GPa, 8.5 in hole, mud 1.2 SG, steel 7850, g = 9.81
OD, ID, E = 0.127, 0.10861, 207e9
EI = E * np.pi / 64 * (OD**4 - ID**4)
W = 7850 * np.pi / 4 * (OD**2 - ID**2) * 9.81 * (1 - 1200 / 7850)
RC = (8.5 * 0.0254 - OD) / 2
INC = np.radians([30.0, 60.0, 90.0])


def test_readme_sinusoidal_and_helical_values():
    # the README prints kN truncated to two decimals: 0.01 kN covers it
    assert bk.sinusoidal_dawson_paslay(EI, W, INC, RC) / 1e3 == pytest.approx([110.82, 145.84, 156.72], abs=0.01)
    assert bk.helical_straight(EI, W, INC, RC) / 1e3 == pytest.approx([156.72, 206.25, 221.63], abs=0.01)


def test_wu_juvkam_wold_and_vertical_forms():
    root = np.sqrt(EI * W * np.sin(INC) / RC)
    assert bk.helical_straight(EI, W, INC, RC, "wu_juvkam_wold") == pytest.approx(2 * (2 * np.sqrt(2) - 1) * root)
    assert bk.vertical_sinusoidal(EI, W) == pytest.approx(1.94 * (EI * W**2) ** (1 / 3))
    assert bk.vertical_helical(EI, W) == pytest.approx(5.55 * (EI * W**2) ** (1 / 3))


def test_curved_hole_formula_limits():
    straight = bk.sinusoidal_dawson_paslay(EI, W, INC, RC)
    # R -> infinity recovers Dawson-Paslay (1e-6 rad/m is R = 1000 km)
    assert bk.sinusoidal_curved_mitchell(EI, W, INC, RC, 1e-9) == pytest.approx(straight, rel=1e-4)
    rates = np.radians([1.0, 3.0, 6.0, 12.0]) / 30.0
    curved = bk.sinusoidal_curved_mitchell(EI, W, np.pi / 2, RC, rates)
    assert np.all(np.diff(curved) > 0) and curved[0] > straight[-1]   # building stabilises the pipe
    # no build (drop or hold) -> straight-hole value
    assert bk.sinusoidal_curved_mitchell(EI, W, INC, RC, -0.001) == pytest.approx(straight)


def test_limits_along_a_well_vertical_floor_and_no_clearance():
    lim = bk.limits(np.full(4, EI), np.full(4, W), np.radians([0.0, 0.01, 60.0, 60.0]),
                    np.array([RC, RC, RC, 0.0]), np.zeros(4))
    v = bk.vertical_sinusoidal(EI, W)
    assert lim.sinusoidal[0] == pytest.approx(v) and lim.sinusoidal[1] == pytest.approx(v)
    assert lim.sinusoidal[2] == pytest.approx(bk.sinusoidal_dawson_paslay(EI, W, np.radians(60.0), RC))
    assert np.isinf(lim.sinusoidal[3]) and np.isinf(lim.helical[3])       # no room to buckle
    assert np.all(lim.helical[:3] > lim.sinusoidal[:3])


def test_flags_where_compression_exceeds_the_limits():
    md = np.arange(0.0, 3000.5, 5.0)
    inc = np.full(md.size, np.radians(60.0))
    model = StationModel.from_arrays(md, inc, np.zeros(md.size), md * np.cos(inc), w=W, mu=0.3, r_torque=0.08,
                                     ei=EI, clearance=RC)
    wob = 250e3
    res = evaluate(model, [LoadCase("dr", wob=wob, rpm=6.0)], helical_contact=False)
    f = res["dr"].force
    sin_l = bk.sinusoidal_dawson_paslay(EI, W, np.radians(60.0), RC)
    hel_l = bk.helical_straight(EI, W, np.radians(60.0), RC)
    assert np.array_equal(res.buckled("dr", "sinusoidal"), -f > sin_l)
    assert np.array_equal(res.buckled("dr", "helical"), -f > hel_l)
    assert res.buckled("dr", "helical")[-1] and not res.buckled("dr")[0]


def test_helical_model_option_flows_through_evaluate():
    md = np.arange(0.0, 1000.5, 10.0)
    inc = np.full(md.size, np.radians(60.0))
    model = StationModel.from_arrays(md, inc, np.zeros(md.size), md * np.cos(inc), w=W, mu=0.3, r_torque=0.08,
                                     ei=EI, clearance=RC)
    chen = evaluate(model, [LoadCase("r", rpm=1.0)], helical_model="chen")
    wjw = evaluate(model, [LoadCase("r", rpm=1.0)], helical_model="wu_juvkam_wold")
    assert wjw.helical_limit / chen.helical_limit == pytest.approx((2 * np.sqrt(2) - 1) / np.sqrt(2))
    assert np.array_equal(wjw.sinusoidal_limit, chen.sinusoidal_limit)
