"""Seed 001's reported behaviour (base case and WOB study, Sections 3 and 3.1), as trends.

The numbers the paper prints that this model does not reproduce (whirl-velocity ranges,
bit bounce at the base case) are compared in examples/pz5_2d/README.md, not asserted here.
"""
import math

import numpy as np
import pytest

from drillstring.lumped import LumpedParameters, run_lumped, summary

WOBS = (40e3, 60e3, 80e3, 100e3)


@pytest.fixture(scope="module")
def study():
    out = {}
    for wob in WOBS:
        ds = run_lumped(LumpedParameters(wob=wob), 20.0)
        out[wob] = (ds, summary(ds, t_from=7.0))
    return out


@pytest.mark.parametrize("wob", WOBS)
@pytest.mark.parametrize("body", ["string", "bha"])
def test_orbits_settle_on_the_low_side(study, wob, body):
    # A body resting on the wall can stay only where tan(angle from the low side) <= mu_e
    # (24.2 deg); friction from the clockwise spin pushes it up the right side (theta < 180).
    theta = study[wob][1][f"theta_mean_deg_{body}"]
    assert 180.0 - math.degrees(math.atan(0.45)) < theta < 180.0


def test_sliding_string_rests_at_the_dynamic_friction_angle(study):
    # base case: the string slides most of the time (stick fraction ~5 %), so along the wall the
    # buoyed weight balances dynamic friction: 180 - atan(mu_d) = 160.7 deg; +-3 deg for the
    # whirl oscillation about that point and the short stick phases.
    s = study[40e3][1]
    assert s["stick_fraction_string"] < 0.2
    assert s["theta_mean_deg_string"] == pytest.approx(180.0 - math.degrees(math.atan(0.35)), abs=3.0)


def test_forward_and_backward_whirl_at_the_base_case(study):
    s = study[40e3][1]
    for body in ("string", "bha"):
        assert s[f"whirl_p01_{body}"] < -0.5 and s[f"whirl_p99_{body}"] > 0.5


def test_bha_moves_more_violently_than_the_string(study):
    ds, s = study[40e3]
    sel = ds.sel(time=slice(7.0, None))
    span = {b: s[f"whirl_p99_{b}"] - s[f"whirl_p01_{b}"] for b in ("string", "bha")}
    assert span["bha"] > span["string"]
    # lateral fluctuation relative to the room each body has
    assert s["r_std_bha"] / 0.0571 > s["r_std_string"] / 0.09625
    # torsion: the bit makes the BHA's speed fluctuate more than the string's
    assert float(sel["phidot2"].std()) > float(sel["phidot1"].std())


def test_mean_rotation_speed_reaches_the_top_drive_speed_after_7_s(study):
    ds, _ = study[40e3]
    wt = 2 * math.pi
    early = ds.sel(time=slice(0.0, 7.0))
    late = ds.sel(time=slice(10.0, 20.0))
    # first 7 s: the string winds up while the bit sticks, the BHA hardly turns
    assert float(early["phidot2"].mean()) < 0.5 * wt
    # afterwards the mean is the top-drive speed; 10 %: the window mean moves by up to 7 % with
    # a 1 nm change of the initial state (sensitivity of the stick-slip, see test_solver)
    assert float(late["phidot2"].mean()) == pytest.approx(wt, rel=0.10)
    assert float(late["phidot1"].mean()) == pytest.approx(wt, rel=0.10)


def test_stick_slip_grows_with_wob(study):
    stick = [study[w][1]["stick_fraction_bha"] for w in WOBS]
    assert all(b >= a for a, b in zip(stick, stick[1:]))
    assert stick[0] < 0.5 < stick[-1]
    sev = [study[w][1]["severity_bha"] for w in WOBS[:3]]
    assert sev[0] < sev[-1]


def test_at_100_kN_the_bodies_lie_on_the_wall_and_bha_whirl_stops(study):
    ds, s = study[100e3]
    sel = ds.sel(time=slice(10.0, None))
    for i, gap in ((1, 0.09625), (2, 0.0571)):
        r = sel[f"r{i}"].values
        # 5 %: the string sits beyond s1 by its static wall penetration N/k_w (3.4 % of s1 at
        # 100 kN with k_w = 5e7 N/m); the BHA keeps bouncing on the undamped wall (Table 1 has
        # no contact damping) and spends most of the time just inside s2 (measured -3.3 %)
        assert np.mean(r) == pytest.approx(gap, rel=0.05)
        assert np.std(r) < 0.05 * gap
    base = study[40e3][1]
    span = s["whirl_p99_bha"] - s["whirl_p01_bha"]
    assert span < 0.1 * (base["whirl_p99_bha"] - base["whirl_p01_bha"])


def _impacts(ds, i):
    c = ds.sel(time=slice(7.0, None))[f"normal_force{i}"].values > 0
    return int(np.sum(c[1:] & ~c[:-1])), float(c.mean())


def test_string_collides_less_and_hugs_the_wall_as_wob_grows(study):
    # Section 3.1: "as the drilling pressure increases, the number of collisions decreases";
    # at 100 kN the string "moves closely along the wellbore"
    counts, contact = zip(*(_impacts(study[w][0], 1) for w in WOBS))
    assert all(b <= a for a, b in zip(counts, counts[1:]))
    assert counts[-1] < 0.5 * counts[0]
    assert all(b >= a for a, b in zip(contact, contact[1:]))
    assert contact[-1] > 0.9


def test_whirl_ranges_of_the_equations_as_printed():
    """Eqs. 12/13 as printed carry no fluid inertia and leave c_l1, c_l2 unset; with C_a = C_d = 0
    the base case whirls over the paper's ranges, BHA [-15, 10] and string [-7, 5] rad/s
    (Section 3). Bounds: the paper's ranges +-~35 %, for reading its figures (+-2 rad/s) and
    the +-1.5 rad/s the chaotic stick-slip moves these percentiles with solver tolerance.
    With Table 1's fluid coefficients applied (the default) the whirl is 4-5x smaller: README."""
    s = summary(run_lumped(LumpedParameters(added_mass_coefficient=0.0, drag_coefficient=0.0), 20.0))
    assert -20.0 < s["whirl_p01_bha"] < -10.0 and 7.0 < s["whirl_p99_bha"] < 20.0
    assert -10.0 < s["whirl_p01_string"] < -3.5 and 3.0 < s["whirl_p99_string"] < 9.0
    span = {b: s[f"whirl_p99_{b}"] - s[f"whirl_p01_{b}"] for b in ("string", "bha")}
    assert span["bha"] > 1.8 * span["string"]  # paper: 25 / 12 = 2.1


def test_faster_top_drive_more_whirl_less_sticking():
    # Conclusion (2): a higher top-drive speed increases the string's vibration; the classic
    # counterpart is that stick-slip weakens as the speed rises
    slow, fast = (summary(run_lumped(LumpedParameters(top_drive_speed=f"{n} rpm"), 20.0)) for n in (40, 100))
    for s in (slow, fast):
        s["span"] = s["whirl_p99_string"] - s["whirl_p01_string"]
    assert fast["span"] > 1.5 * slow["span"]
    assert fast["stick_fraction_bha"] < 0.5 * slow["stick_fraction_bha"]
