"""Integrator checks: against scipy, independence of the tolerance and of the regularization."""
import numpy as np
import pytest

from drillstring.errors import CaseError, ConvergenceError
from drillstring.lumped import LumpedParameters, derive, run_lumped, summary
from drillstring.lumped.equations import pack
from drillstring.lumped.solver import SolverOptions, integrate


def test_matches_scipy_lsoda_over_the_impact_transient():
    """0.6 s from rest: the bodies fall onto the wall, bounce, the bit loads up (all contact
    switches fire). Independent integrator (LSODA) at tight tolerance; agreement to 1e-5 m in
    the displacements is far below the 2 cm scale of the motion."""
    p = LumpedParameters()
    pv = pack(p, derive(p))
    a = integrate(pv, 0.6, options=SolverOptions(rtol=1e-9, atol=1e-11, dt_out=1e-2))
    b = integrate(pv, 0.6, options=SolverOptions(rtol=1e-9, atol=1e-11, dt_out=1e-2, method="scipy-LSODA"))
    np.testing.assert_allclose(a.y[:, [0, 1, 2, 4, 5, 6]], b.y[:, [0, 1, 2, 4, 5, 6]], atol=1e-5)
    np.testing.assert_allclose(a.y[:, [3, 7]], b.y[:, [3, 7]], atol=1e-4)


def test_short_horizon_converges_with_tolerance():
    """First 3 s (fall onto the wall, bounces, wind-up, first slip), against a rtol 1e-10 run:
    at rtol 1e-5 the displacements are within 1e-5 m (1e-3 of the cm-scale motion) and the
    error falls by at least 100x at rtol 1e-9 (measured 2.4e-6 -> 9e-9 m: the error control works
    through the contact switches; the steps are mostly stability-limited, hence the slow fall)."""
    p = LumpedParameters()
    pv = pack(p, derive(p))
    cols = [0, 1, 2, 4, 5, 6]
    ref = integrate(pv, 3.0, options=SolverOptions(rtol=1e-10, atol=1e-12)).y[:, cols]
    err = [np.abs(integrate(pv, 3.0, options=SolverOptions(rtol=tol, atol=tol * 1e-2)).y[:, cols] - ref).max()
           for tol in (1e-5, 1e-9)]
    assert err[0] < 1e-5
    assert err[1] < err[0] / 100


@pytest.fixture(scope="module")
def base_runs():
    p = LumpedParameters()
    return {tol: summary(run_lumped(p, 20.0, rtol=tol, atol=tol * 1e-2)) for tol in (1e-6, 1e-8)}


@pytest.mark.parametrize("key, tol", [
    # Over 20 s the stick-slip is sensitive to initial conditions (a 1 nm change of the initial
    # state moves the BHA's mean speed after 7 s by up to 7 %, README), so single samples
    # diverge between tolerances and only statistics can agree. Default rtol 1e-6 against 1e-8,
    # measured: whirl percentiles and std within 0.1-4 %, stick fraction 1 %, mean speeds 1 %,
    # whirl angle 0.4 %. (rtol 1e-5 is too loose: the BHA's whirl tail moves by 13 %.)
    ("whirl_p01_bha", 0.05), ("whirl_p99_bha", 0.05), ("whirl_p01_string", 0.05), ("whirl_p99_string", 0.05),
    ("whirl_std_bha", 0.06), ("speed_mean_bha", 0.03), ("speed_mean_string", 0.03),
    ("theta_mean_deg_bha", 0.01), ("stick_fraction_bha", 0.03), ("r_mean_string", 1e-3),
])
def test_statistics_do_not_depend_on_tolerance(base_runs, key, tol):
    assert base_runs[1e-6][key] == pytest.approx(base_runs[1e-8][key], rel=tol)


def test_regularization_converges():
    """The smooth sign tanh(v/v_r) stands for Coulomb's law. Before the motion turns chaotic the
    bit sticks while the string winds up and breaks away near 6.8 s: that instant converges
    (measured 6.726, 6.757, 6.794, 6.792 s for v_r = 8, 4, 2, 0.5 mm/s; 5 ms allowed, five output
    steps) and the creep of the 'stuck' bit shrinks with v_r (first order, 1.92 -> 1.75 rad).
    Over 20 s, statistics move with v_r by up to 8 % (stick fraction) and the BHA's whirl extremes
    by up to 30 % (single slip events, README)."""
    out = []
    for v in (0.004, 0.002, 0.0005):
        ds = run_lumped(LumpedParameters(regularization_velocity=v), 7.5, dt_out=1e-3)
        t, w = ds["time"].values, ds["phidot2"].values
        k = int(np.argmax((t > 3.0) & (w > 1.0)))
        out.append((t[k], float(ds["phi2"][k])))
    assert abs(out[1][0] - out[2][0]) < 5e-3
    assert abs(out[0][0] - out[2][0]) > abs(out[1][0] - out[2][0])
    assert out[0][1] > out[1][1] > out[2][1]


def test_step_budget_raises_convergence_error():
    p = LumpedParameters()
    with pytest.raises(ConvergenceError, match="max_steps"):
        integrate(pack(p, derive(p)), 1.0, options=SolverOptions(max_steps=100))


def test_bad_solver_options():
    with pytest.raises(CaseError):
        SolverOptions(rtol=0.0)
    with pytest.raises(CaseError):
        SolverOptions(method="euler")
