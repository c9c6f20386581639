"""The seed-002 wall law (eq. 1 as written: sharp onset, a linear spring-dashpot that may pull
while the string is in the wall) beside today's smoothed law, in the one implementation
(fem.contact.contact_node) and its compiled residual sweep (contact_pass)."""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.fem.contact import contact_kernel, contact_pass, damping_ratio


def _params(n, law, rng):
    c = np.full(n, 0.02)
    mu = np.where(np.arange(n) % 3 == 0, 0.0, 0.3)
    mu_s = np.where(np.arange(n) % 2 == 0, 1.5, 1.0) * mu            # Stribeck on half of them
    ds = np.full(n, 0.0 if law == "seed002" else 1e-3)
    pull = np.full(n, 1.0 if law == "seed002" else 0.0)
    return (c, np.full(n, 0.06), np.full(n, 2e8), np.full(n, 5e4), mu, np.full(n, 0.01), ds, mu_s,
            np.full(n, 0.2), pull)


@pytest.mark.parametrize("law", ["smooth", "seed002"])
def test_the_compiled_sweep_is_the_law_in_every_regime(law):
    rng = np.random.default_rng(7)
    n = 600
    par = _params(n, law, rng)
    c = par[0]
    # off the wall, within the smoothing depth, beyond it; velocities that press and that pull
    rho = c + rng.choice([-1e-3, 2e-4, 5e-4, 3e-3], n) * rng.uniform(0.2, 1.0, n)
    ang = rng.uniform(-np.pi, np.pi, n)
    x = np.zeros((n, 4))
    x[:, 1], x[:, 2] = rho * np.cos(ang), rho * np.sin(ang)
    xd = rng.normal(scale=[0.2, 5.0, 5.0, 6.0], size=(n, 4))
    f_ref, _, _, Fn_ref = contact_kernel(x, xd, *par)
    qf, vf = np.zeros(6 * n), np.zeros(6 * n)
    qf.reshape(-1, 6)[:, :4], vf.reshape(-1, 6)[:, :4] = x, xd
    fc, Fn, f = np.zeros((n, 4)), np.zeros(n), np.zeros(6 * n)
    contact_pass(qf, vf, np.arange(n), np.ascontiguousarray(np.stack(par, axis=1)), fc, Fn, f)
    inside = rho > c
    # every regime is met: off the wall, pressing, and in the wall with the dashpot pulling
    assert np.any(~inside) and np.any(Fn_ref > 0)
    if law == "seed002":
        assert np.any(Fn_ref < 0)                 # eq. 1 lets the dashpot pull
        assert np.all(Fn_ref[~inside] == 0)
    else:
        assert np.all(Fn_ref >= 0) and np.any(inside & (Fn_ref == 0))
    scale = np.abs(Fn_ref).max()
    assert np.abs(Fn - Fn_ref).max() <= 1e-12 * scale        # round-off: the same arithmetic
    assert np.abs(fc - f_ref).max() <= 1e-12 * np.abs(f_ref).max()
    assert np.array_equal(f.reshape(-1, 6)[:, :4], -fc)
    # a pulling dashpot gives no friction
    pulling = Fn_ref < 0
    assert np.all(f_ref[pulling][:, [0, 3]] == 0)


def test_seed002_law_jacobians_match_finite_differences():
    rng = np.random.default_rng(3)
    n = 40
    par = _params(n, "seed002", rng)
    rho = par[0] + rng.uniform(1e-4, 2e-3, n)
    ang = rng.uniform(-np.pi, np.pi, n)
    x = np.zeros((n, 4))
    x[:, 1], x[:, 2] = rho * np.cos(ang), rho * np.sin(ang)
    xd = rng.normal(scale=[0.2, 0.5, 0.5, 6.0], size=(n, 4))
    f, Jq, Jv, Fn = contact_kernel(x, xd, *par)
    h = 1e-8
    for j in range(4):
        dx = np.zeros((n, 4))
        dx[:, j] = h
        fq = (contact_kernel(x + dx, xd, *par)[0] - contact_kernel(x - dx, xd, *par)[0]) / (2 * h)
        dv = dx * 1e2
        fv = (contact_kernel(x, xd + dv, *par)[0] - contact_kernel(x, xd - dv, *par)[0]) / (2 * h * 1e2)
        # central differences of a smooth law: O(h²) truncation, O(ε f/h) round-off
        np.testing.assert_allclose(Jq[:, :, j], fq, rtol=1e-5, atol=1e-6 * np.abs(Jq).max())
        np.testing.assert_allclose(Jv[:, :, j], fv, rtol=1e-5, atol=1e-6 * np.abs(Jv).max())


def drop(e, law="seed002", sweep=False, m=50.0, k=2e8, v1=1.0, steps_per_period=4000):
    """A mass m (kg) hitting the wall at v1 (m/s) on the law: (restitution, contact duration)."""
    zeta = float(damping_ratio(e))
    cd = 2 * zeta * np.sqrt(k * m)
    par = [np.array([v]) for v in (0.02, 0.06, k, cd, 0.0, 0.01, 0.0 if law == "seed002" else 2e-5, 0.0, 0.2,
                                   1.0 if law == "seed002" else 0.0)]
    cpar = np.ascontiguousarray(np.stack(par, axis=1))
    qf, vf = np.zeros(6), np.zeros(6)
    fc, Fn, ff = np.zeros((1, 4)), np.zeros(1), np.zeros(6)

    def force(y, yd):
        if sweep:
            qf[1], vf[1] = y, yd
            contact_pass(qf, vf, np.arange(1), cpar, fc, Fn, ff)
            return fc[0, 1]
        return contact_kernel(np.array([[0.0, y, 0.0, 0.0]]), np.array([[0.0, yd, 0.0, 0.0]]), *par)[0][0, 1]

    wn = np.sqrt(k / m)
    dt = 2 * np.pi / wn / steps_per_period
    y, yd, t = 0.02, v1, 0.0            # at the wall, moving into it
    t_in = 0.0
    for _ in range(20 * steps_per_period):   # RK4
        def acc(yy, vv):
            return force(yy, vv) / m
        k1y, k1v = yd, acc(y, yd)
        k2y, k2v = yd + 0.5 * dt * k1v, acc(y + 0.5 * dt * k1y, yd + 0.5 * dt * k1v)
        k3y, k3v = yd + 0.5 * dt * k2v, acc(y + 0.5 * dt * k2y, yd + 0.5 * dt * k2v)
        k4y, k4v = yd + dt * k3v, acc(y + dt * k3y, yd + dt * k3v)
        y_new = y + dt / 6 * (k1y + 2 * k2y + 2 * k3y + k4y)
        yd_new = yd + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        if y_new < 0.02 <= y:            # leaves the wall: interpolate the crossing
            s = (y - 0.02) / (y - y_new)
            return -(yd + s * (yd_new - yd)) / v1, t + s * dt - t_in
        y, yd, t = y_new, yd_new, t + dt
    raise AssertionError("the mass did not leave the wall")


@pytest.mark.parametrize("e", [0.3, 0.6, 0.9])
def test_a_dropped_mass_bounces_with_the_set_restitution_in_the_damped_spring_time(e):
    m, k = 50.0, 2e8
    zeta = float(damping_ratio(e))
    t_closed = np.pi / (np.sqrt(k / m) * np.sqrt(1 - zeta ** 2))     # half a damped period
    for sweep in (False, True):
        r, dur = drop(e, sweep=sweep, m=m, k=k)
        assert abs(r - e) <= 0.02 * e                 # the 2 % (RK4 at 4000 steps/period: ~1e-9)
        assert abs(dur - t_closed) <= 1e-3 * t_closed  # crossing interpolated: well inside a step (1/4000 period)


def test_the_smooth_law_dissipates_differently_and_the_case_selects_the_paper_law():
    # today's law (C¹ onset over δ_s, no pull) is not the closed form: it is why the option exists
    r_smooth, _ = drop(0.6, law="smooth", v1=0.05)
    assert abs(r_smooth - 0.6) > 0.02 * 0.6
    from drillstring.fem.build import wall_contact_of
    from drillstring.transient.build import mesh_of
    from transient_cases import short_well
    case = short_well()
    d = case.model_dump(by_alias=True)
    d["hole"][0]["contact_law"] = "seed002"
    from drillstring.case import case_from_dict
    paper = case_from_dict(d)
    w = wall_contact_of(mesh_of(paper), laws=[h.contact_law for h in paper.hole_sections])
    assert np.all(np.asarray(w.pull)) and np.all(np.asarray(w.delta_s) == 0)
    w0 = wall_contact_of(mesh_of(case), laws=[h.contact_law for h in case.hole_sections])
    assert not np.any(w0.pull)


def test_the_fe_statics_take_the_seed002_law_through_the_same_kernel():
    from drillstring.case import case_from_dict
    from drillstring.fem.analysis import static_analysis
    from transient_cases import short_well
    case = short_well()
    d = case.model_dump(by_alias=True)
    d["hole"][0]["contact_law"] = "seed002"
    a, b = static_analysis(case), static_analysis(case_from_dict(d))
    # six load cases converge with the sharp law; the laws differ only within the smoothing
    # depth (static δ_s ≤ 0.3 mm: the contact force shifts by k δ_s/2 at equal penetration), so
    # hook loads and torques agree to well under 0.2 % (measured 0.05 %)
    np.testing.assert_allclose(np.asarray(b.hook_load), np.asarray(a.hook_load), rtol=2e-3)
    np.testing.assert_allclose(np.asarray(b.surface_torque), np.asarray(a.surface_torque), rtol=2e-3, atol=1.0)
    assert not np.array_equal(np.asarray(b.hook_load), np.asarray(a.hook_load))   # a different law did act
