"""Validation README section 2: soft-string T&D on the vertical / 3 deg per 30 m build / horizontal well."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from drillstring.tnd.analysis import evaluate
from drillstring.tnd.loadcases import LoadCase
from drillstring.tnd.stations import StationModel

from tnd_wells import RADIUS, jbuild_well

W = 221.92          # N/m: the README's buoyed weight; its hook loads are computed with this value
MU = 0.25
R_PIPE = 0.0635     # m, torque radius (no tool joints)
README = {"pick_up": 432.94e3, "slack_off": 245.51e3, "rotating_off_bottom": 349.07e3}
CASES = (LoadCase("pick_up", hook_speed=1.0), LoadCase("slack_off", hook_speed=-1.0),
         LoadCase("rotating_off_bottom", rpm=1.0))


def exact_ode(sign: float) -> float:
    """Hook load of the 2-D soft-string ODE, integrated independently of the package (N).

    Going up from the bit: horizontal leg dF = mu w dL, then along the bend (inc from 90 deg
    to 0) dF/d(inc) = -R (w cos(inc) + sign mu |F/R - w sin(inc)|), then the vertical w*1000.
    """
    f = sign * MU * W * 1000.0
    sol = solve_ivp(lambda a, F: [-RADIUS * (W * np.cos(a) + sign * MU * abs(F[0] / RADIUS - W * np.sin(a)))],
                    (np.pi / 2, 0.0), [f], rtol=1e-12, atol=1e-6)
    return float(sol.y[0, -1] + W * 1000.0)


def hook_loads(ds: float) -> dict[str, float]:
    md, inc, azi, tvd = jbuild_well(ds)
    model = StationModel.from_arrays(md, inc, azi, tvd, w=W, mu=MU, r_torque=R_PIPE)
    res = evaluate(model, CASES, helical_contact=False)
    return res.hook_loads()


def test_exact_ode_matches_readme():
    # README prints kN to two decimals: 0.01 kN is the rounding of the published numbers
    assert exact_ode(+1.0) == pytest.approx(README["pick_up"], abs=10.0)
    assert exact_ode(-1.0) == pytest.approx(README["slack_off"], abs=10.0)


def test_one_metre_stations_within_005_kN():
    hl = hook_loads(1.0)
    for name, ref in README.items():
        # README: a Johancsik model with 1 m stations lands within 0.05 kN of the exact ODE
        assert hl[name] == pytest.approx(ref, abs=50.0), name


def test_thirty_metre_stations_within_1_kN():
    hl = hook_loads(30.0)
    for name, ref in README.items():
        assert hl[name] == pytest.approx(ref, abs=1.0e3), name  # README: "within about 1 kN" at 30 m


def test_static_is_buoyed_weight_times_tvd():
    hl = hook_loads(30.0)
    tvd = 1000.0 + RADIUS
    # axial weight is integrated exactly along each arc, so only round-off remains
    assert hl["rotating_off_bottom"] == pytest.approx(W * tvd, rel=1e-12)


def test_error_falls_first_order_with_station_spacing():
    ref = {"pick_up": exact_ode(+1.0), "slack_off": exact_ode(-1.0)}
    spacings = np.array([30.0, 10.0, 3.0, 1.0])
    for name in ref:
        err = np.array([abs(hook_loads(ds)[name] - ref[name]) for ds in spacings])
        assert np.all(np.diff(err) < 0), (name, err)        # error shrinks with every refinement
        slope = np.polyfit(np.log(spacings), np.log(err), 1)[0]
        # explicit Johancsik recursion (force at the element's lower end): first order
        assert 0.85 < slope < 1.15, (name, slope, err)
