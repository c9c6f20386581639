"""Closed forms derived for the soft-string model, and limits every load case must respect."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from drillstring.tnd.analysis import evaluate
from drillstring.tnd.loadcases import LoadCase, combined, standard_load_cases
from drillstring.tnd.softstring import friction_split, integrate
from drillstring.tnd.stations import StationModel

from tnd_wells import jbuild_well

W, MU, R, L = 250.0, 0.3, 0.08, 2000.0
WOB, TOB = 60e3, 5e3


def straight(inc_deg: float, ds: float = 10.0, azi_deg: float = 0.0, **kw) -> StationModel:
    """Straight hole at constant inclination from surface (a tangent section), length L."""
    md = np.arange(0.0, L + ds / 2, ds)
    inc = np.full(md.size, np.radians(inc_deg))
    return StationModel.from_arrays(md, inc, np.full(md.size, np.radians(azi_deg)), md * np.cos(inc),
                                    w=W, mu=kw.pop("mu", MU), r_torque=R, **kw)


@pytest.mark.parametrize("inc_deg", [0.0, 30.0, 60.0, 90.0])
def test_straight_inclined_hole_every_load_case(inc_deg):
    a = np.radians(inc_deg)
    v, omega = 0.3, 2 * np.pi
    cases = standard_load_cases(wob=WOB, tob=TOB, rpm=omega, trip_speed=v)
    res = evaluate(straight(inc_deg), cases, helical_contact=False, check_wob=False)
    ax, nrm = W * L * np.cos(a), W * L * np.sin(a)   # axial weight and wall force of the whole string
    split = np.hypot(v, omega * R)
    expected = {  # hook load, surface torque
        "pick_up": (ax + MU * nrm, 0.0),
        "slack_off": (ax - MU * nrm, 0.0),
        "rotating_off_bottom": (ax, MU * nrm * R),
        "rotary_drilling": (ax - WOB, TOB + MU * nrm * R),
        "sliding": (ax - WOB - MU * nrm, TOB),
        "back_reaming": (ax + MU * nrm * v / split, MU * nrm * R * omega * R / split),
    }
    for name, (hl, tq) in expected.items():
        # the wall force does not depend on tension in a straight hole: the recursion is exact
        assert res[name].hook_load == pytest.approx(hl, rel=1e-10, abs=1e-6), name
        assert res[name].surface_torque == pytest.approx(tq, rel=1e-10, abs=1e-6), name
        q = res.normal_per_length(name)
        assert np.allclose(q, W * np.sin(a), rtol=1e-10, atol=1e-9)


def test_vertical_well_gives_buoyed_weight_for_all_cases():
    res = evaluate(straight(0.0), standard_load_cases(wob=WOB, tob=TOB), check_wob=False)
    for name, r in res.cases.items():
        assert r.hook_load + r.case.wob == pytest.approx(W * L, rel=1e-12), name
        assert r.surface_torque == pytest.approx(r.case.tob, abs=1e-9), name


def test_zero_friction_is_static_for_all_cases():
    md, inc, azi, tvd = jbuild_well(5.0)
    model = StationModel.from_arrays(md, inc, azi, tvd, w=W, mu=0.0, r_torque=R)
    res = evaluate(model, standard_load_cases(wob=WOB, tob=TOB), helical_contact=False)
    static = W * tvd[-1]
    for name, r in res.cases.items():
        assert r.hook_load + r.case.wob == pytest.approx(static, rel=1e-12), name
        assert r.surface_torque == pytest.approx(r.case.tob, abs=1e-9), name


def test_combined_case_reduces_to_its_limits():
    md, inc, azi, tvd = jbuild_well(5.0)
    model = StationModel.from_arrays(md, inc, azi, tvd, w=W, mu=MU, r_torque=R)
    base = evaluate(model, [LoadCase("pu", hook_speed=1.0), LoadCase("rot", rpm=2 * np.pi)],
                    helical_contact=False)
    slow = evaluate(model, [combined("c", 1e-9, 2 * np.pi)], helical_contact=False)["c"]
    still = evaluate(model, [combined("c", 0.3, 1e-12)], helical_contact=False)["c"]
    # tiny hook speed -> rotating off bottom; tiny rpm -> pick-up (limits of the speed split)
    assert slow.hook_load == pytest.approx(base["rot"].hook_load, rel=1e-8)
    assert slow.surface_torque == pytest.approx(base["rot"].surface_torque, rel=1e-8)
    assert still.hook_load == pytest.approx(base["pu"].hook_load, rel=1e-8)
    assert still.surface_torque == pytest.approx(0.0, abs=1e-6)
    # in between, hook load falls and torque rises monotonically as rotation takes over
    rpms = np.linspace(0.1, 20.0, 8)
    mix = evaluate(model, [combined(f"c{k}", 0.3, w) for k, w in enumerate(rpms)], helical_contact=False)
    hl = np.array([r.hook_load for r in mix.cases.values()])
    tq = np.array([r.surface_torque for r in mix.cases.values()])
    assert np.all(np.diff(hl) < 0) and np.all(np.diff(tq) > 0)
    assert base["rot"].hook_load < hl.min() and hl.max() < base["pu"].hook_load


def test_horizontal_turn_matches_3d_ode():
    """A horizontal circular turn (inc 90 deg): N = sqrt((F k)^2 + w^2) per length, through north."""
    k = np.radians(5.0) / 30.0
    length = np.radians(120.0) / k          # 120 deg of turn: azimuth 300 -> 60 deg
    f_bit = 20e3                            # pulled at the bit end, picked up from the other end
    ref = solve_ivp(lambda s, F: [MU * np.hypot(F[0] * k, W)], (0.0, length), [f_bit], rtol=1e-12,
                    atol=1e-6).y[0, -1]
    errs = []
    for ds in (4.0, 2.0, 1.0):
        md = np.linspace(0.0, length, int(round(length / ds)) + 1)
        azi = np.mod(np.radians(300.0) + k * md, 2 * np.pi)
        model = StationModel.from_arrays(md, np.full(md.size, np.pi / 2), azi, np.zeros(md.size),
                                         w=W, mu=MU, r_torque=R)
        s_ax, c_tq = friction_split(1.0, 0.0, model.r_torque)
        f, *_ = integrate(model.tangent, model.md, model.tvd, model.w, model.mu, model.r_torque, s_ax, c_tq,
                          f_bit, 0.0)
        errs.append(abs(f[0] - ref))
    # first-order scheme: halving the spacing halves the error (ratio 4 over two halvings)
    assert errs[0] / errs[-1] == pytest.approx(4.0, rel=0.1)
    assert errs[-1] < 5e-4 * ref            # 1 m stations: measured 1.9e-4 relative


def test_azimuth_wrap_through_north_is_a_small_turn():
    """A turn 350 -> 10 deg gives the same loads as 170 -> 190 deg and as 10 -> 30 deg."""
    md = np.linspace(0.0, 600.0, 601)
    inc = np.full(md.size, np.radians(60.0))
    res = []
    for a0 in (350.0, 170.0, 10.0):
        azi = np.mod(np.radians(a0 + 20.0 * md / md[-1]), 2 * np.pi)
        model = StationModel.from_arrays(md, inc, azi, md * np.cos(inc), w=W, mu=MU, r_torque=R)
        res.append(evaluate(model, [LoadCase("pu", hook_speed=1.0)], helical_contact=False)["pu"].hook_load)
    assert res[0] == pytest.approx(res[1], rel=1e-12) and res[0] == pytest.approx(res[2], rel=1e-12)
    straight_hl = W * 600.0 * (np.cos(inc[0]) + MU * np.sin(inc[0]))
    # a 20 deg turn adds a few per cent at most; a mis-wrapped 340 deg turn would add far more
    assert straight_hl < res[0] < 1.05 * straight_hl


def test_mitchell_helical_wall_force_closed_form():
    """Horizontal hole, sliding, compression above the helical limit everywhere.

    With P the compression and x measured up from the bit, dP/dx = mu (w + r P^2 / (4 EI)),
    so P(x) = a tan(mu w x / a + atan(P0 / a)) with a = sqrt(4 EI w / r).
    """
    ei, r_c = 207e9 * 4.0e-6, 0.05
    a = np.sqrt(4 * ei * W / r_c)
    p0 = 400e3                          # well above the helical limit (~2 sqrt(2 EI w / r) ~ 2e4 N)
    length = 200.0
    errs = []
    for ds in (0.4, 0.2, 0.1):
        md = np.arange(0.0, length + ds / 2, ds)
        model = StationModel.from_arrays(md, np.full(md.size, np.pi / 2), np.zeros(md.size), np.zeros(md.size),
                                         w=W, mu=MU, r_torque=R, ei=ei, clearance=r_c)
        res = evaluate(model, [LoadCase("sl", wob=p0, hook_speed=-1.0)], check_wob=False)
        assert np.all(res["sl"].buckling[1:] == 2)
        exact = a * np.tan(MU * W * length / a + np.arctan(p0 / a))
        errs.append(abs(-res["sl"].hook_load - exact) / exact)
    assert errs[-1] < 2e-3              # 0.1 m stations; first-order scheme
    assert errs[0] / errs[-1] == pytest.approx(4.0, rel=0.15)
    # the helical term makes the drag larger than plain Coulomb drag on the weight alone
    assert -res["sl"].hook_load > p0 + MU * W * length
