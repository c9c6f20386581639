"""Validation README section 6: off-bottom torsional stick-slip, Aarsnes & Shor (2018), Well B.

Runs of 30 s at dt = 10 ms on 25 m elements (103 nodes), from rest, PI top drive at 40 rpm.
"""
import numpy as np
import pytest

from drillstring.torsion import simulate
from drillstring.torsion.analysis import (breakoff_torque_estimate, first_breakoff,
                                          minimum_torque_estimate, stick_slip_period)

from torsion_well_b import DATA, well_b_model, well_b_segments

T_END, DT = 30.0, 0.01
OMEGA_C = DATA["omega_c"]
TRAVEL = DATA["md"] / np.sqrt(DATA["pipe"]["G"] / DATA["rho"])       # L / c = 0.90 s


def _run(**kw):
    m = well_b_model(**kw)
    return m, simulate(m, T_END, DT)


@pytest.fixture(scope="module")
def base():
    return _run()


@pytest.fixture(scope="module")
def f_rat_runs(base):
    return {0.65: base[1], 0.85: _run(f_rat=0.85)[1], 1.0: _run(f_rat=1.0)[1]}


def _tau_m_quadrature(bha_as_published=False):
    """The README integral tau_m = int mu g sin(alpha) rho A r_o dx on a 1 cm grid (no model)."""
    lengths, od, id_, _ = well_b_segments()
    if bha_as_published:        # the authors' code: one 230 m BHA of length-weighted A and r_o
        w = np.array(DATA["bha"]["lengths"])
        A_bha = np.sum(w * np.pi / 4 * (od[1:] ** 2 - id_[1:] ** 2)) / w.sum()
        Ar = np.array([np.pi / 4 * (od[0] ** 2 - id_[0] ** 2) * od[0] / 2,
                       A_bha * np.sum(w * od[1:] / 2) / w.sum()])
        lengths = np.array([lengths[0], DATA["bha"]["total_length"]])
    else:
        Ar = np.pi / 4 * (od ** 2 - id_ ** 2) * od / 2
    edges = np.concatenate(([0.0], np.cumsum(lengths)))
    x = np.linspace(0.0, DATA["md"], 250001)
    alpha = np.radians(np.interp(x, DATA["inclination_md"], DATA["inclination_deg"]))
    seg = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, lengths.size - 1)
    f = DATA["mu"] * 9.80665 * np.sin(alpha) * DATA["rho"] * Ar[seg]
    return np.trapezoid(f, x)


def test_tau_m_from_the_data():
    m = well_b_model()
    # midpoint rule on 25 m elements vs the 1 cm quadrature: the profile is piecewise smooth with
    # kinks at node positions only where segments meet, sin(alpha) curvature error ~1e-4
    assert breakoff_torque_estimate(m.string) == pytest.approx(_tau_m_quadrature(), rel=5e-4)
    # the published ~19.5 kN*m comes from the authors' length-weighted BHA (19.52 kN*m); the four
    # sections scaled to 230 m give 20.08 kN*m (3 % more: larger sections carry more A r_o)
    assert _tau_m_quadrature(bha_as_published=True) == pytest.approx(DATA["published_tau_m"],
                                                                     rel=2.6e-3)   # 19.5 rounded
    assert _tau_m_quadrature() == pytest.approx(20.08e3, rel=1e-3)


def test_breakoff_torque_and_minimum_after_it(base):
    m, r = base
    tau_m = breakoff_torque_estimate(m.string)
    b = first_breakoff(r.t, r.surface_torque, r.bit_speed, OMEGA_C, TRAVEL)
    # break-off within 5 % of tau_m (README / issue 5). Measured -2.4 %; over 12.5-50 m elements
    # and 2.5-10 ms steps it stays within -5 % .. +4 %; the authors' scheme (ported for a check)
    # gives -1.7 % on the same measure
    assert b.torque_max == pytest.approx(tau_m, rel=0.05)
    assert 5.0 < b.t_max < 10.0                                     # ~16 rad of wind-up at 4.2 rad/s
    # minimum after break-off near tau_m (1 - 2 (1 - f_rat)) = 6.0 kN*m: measured +0.056 tau_m;
    # across the same discretizations -0.04 .. +0.06 tau_m, the authors' scheme +0.05 .. +0.10 tau_m
    # (the estimate takes an instantaneous release of the whole string), hence 0.1 tau_m
    est = minimum_torque_estimate(tau_m, DATA["f_rat"])
    assert abs(b.torque_min - est) < 0.1 * tau_m
    assert b.torque_min < 0.8 * DATA["f_rat"] * tau_m               # a true overshoot below kinetic
    # and the bit sticks again: stick-slip is sustained at f_rat = 0.65
    late = r.t >= 20.0
    assert r.bit_speed[late].min() < 0.1
    assert r.bit_speed[late].max() > 2.5 * DATA["rpm"] * np.pi / 30


def test_oscillation_dies_out_as_f_rat_rises(f_rat_runs):
    late = {k: v.t >= 20.0 for k, v in f_rat_runs.items()}
    amp = {k: np.ptp(r.surface_torque[late[k]]) for k, r in f_rat_runs.items()}
    # peak-to-peak surface torque over 20-30 s falls as f_rat rises (measured 18.4, 12.9, 2.5 kN*m)
    assert amp[0.65] > amp[0.85] > amp[1.0]
    assert amp[1.0] < 0.25 * amp[0.65]
    # at f_rat = 1 the bit no longer sticks: it stays above the threshold and converges to the
    # surface speed (measured 2.25-6.35 rad/s over 20-30 s, 3.7-4.7 over 50-60 s)
    r1 = f_rat_runs[1.0]
    assert r1.bit_speed[late[1.0]].min() > OMEGA_C
    for k in (0.65, 0.85):
        assert f_rat_runs[k].bit_speed[late[k]].min() < 0.1        # still sticking


def test_higher_rpm_shortens_the_period(base):
    m, r40 = base
    tau_m = breakoff_torque_estimate(m.string)
    _, r80 = _run(rpm=80.0)
    p40 = stick_slip_period(r40.t, r40.surface_torque, 12.0, 0.2 * tau_m)
    p80 = stick_slip_period(r80.t, r80.surface_torque, 12.0, 0.2 * tau_m)
    # measured 7.3 s at 40 rpm, 5.6 s at 80 rpm (6.1 s at 60 rpm): the stick phase, the time to
    # wind the twist deficit back up, shortens with speed; 10 % keeps clear of peak-picking jitter
    assert np.isfinite(p40) and np.isfinite(p80)
    assert p80 < 0.9 * p40
