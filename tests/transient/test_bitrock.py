"""Bit–rock laws: bit bounce on the spring–dashpot rock (closed form of a mass on a spring),
the RGD depth of cut and its blade delay, and consistent Jacobians."""
from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from drillstring.transient import prepare, run_transient
from drillstring.transient.bitrock import RateIndependentBit, RGDBit

from transient_cases import vertical_collar


def test_bit_bounce_flight_time_matches_mass_on_spring(tmp_path):
    """A 10 m collar pressed on the rock with 20 kN, then the hook load raised so only 2 kN
    remain: the BHA springs back, the bit leaves the rock and flies. For a rigid mass m on a rock
    spring k (collar axially 45× stiffer than the rock) released from δ0 about δe: lift-off at
    t1 = arccos(−δe/A)/ω, A = δ0 − δe, at speed v = ω√(A² − δe²); in flight the net 2 kN
    decelerates it: flight time 2 m v / ΔW."""
    k, wob0, wob1 = 4.0e6, 20e3, 2e3
    sim = {"run": "drilling", "duration": "0.45 s", "dt": "0.25 ms", "wob": wob0,
           "top_drive": {"rpm": 0.0},
           "bit": {"law": "rate_independent", "rock_stiffness": k, "rock_damping": 0.0, "rop": 0.0,
                   "contact_smoothing": 1e-7},
           "damping": {"alpha": 0.0, "beta": 1e-5}, "output": {"snapshot_interval": "0.1 s"}}
    case = vertical_collar(sim, length=10.0, element="1 m")
    p0 = prepare(case)
    weight_minus_wob = p0.info["hook_load_static"]
    sim["axial"] = {"top": "hook_load", "hook_load": weight_minus_wob + (wob0 - wob1)}
    case = vertical_collar(sim, length=10.0, element="1 m")
    p = prepare(case)
    m = float(np.sum(p.model.sec.m_axial * p.model.L))
    path = run_transient(case, tmp_path / "bounce.nc", prepared=p)
    with xr.open_dataset(path) as ds:
        t, W = ds["time"].values, ds["wob"].values
    off = W <= 0.0
    assert off.any(), "the bit never left the rock"
    i1 = np.argmax(off)
    i2 = i1 + np.argmax(~off[i1:])
    omega = np.sqrt(k / m)
    de, d0 = wob1 / k, wob0 / k
    A = d0 - de
    t1 = np.arccos(-de / A) / omega
    flight = 2.0 * m * omega * np.sqrt(A * A - de * de) / wob1
    # 2 %: rigid-mass idealization of a collar 45× stiffer than the rock (≈ 1 % on ω) and the
    # 0.25 ms sampling (0.1 % of the flight)
    assert t[i1] == pytest.approx(t1, rel=0.02)
    assert t[i2] - t[i1] == pytest.approx(flight, rel=0.02)


def _fd_check(term, t, q, v, dofs, h=1e-7):
    f0, K, C = term.evaluate(t, q, v)
    Kd = K.toarray() if K is not None else np.zeros((q.size, q.size))
    Cd = C.toarray() if C is not None else np.zeros((q.size, q.size))
    for j in dofs:
        for x, J in ((q, Kd), (v, Cd)):
            xp = x.copy()
            xp[j] += h
            fp = term.evaluate(t, xp if x is q else q, xp if x is v else v)[0]
            xm = x.copy()
            xm[j] -= h
            fm = term.evaluate(t, xm if x is q else q, xm if x is v else v)[0]
            np.testing.assert_allclose((fp - fm) / (2 * h), J[:, j], rtol=1e-5, atol=1e-3)


def test_rate_independent_law_values_and_jacobian():
    n = 3
    bit = RateIndependentBit(n, k=4e6, c=2e4, rop=0.002, x_r0=0.0, mu_bit=0.6, radius=0.0762,
                             weakening_ratio=0.78, omega_c=1.0, omega_reg=0.05, delta_s=1e-4)
    q = np.zeros(6 * n)
    v = np.zeros(6 * n)
    iu, ith = 6 * (n - 1), 6 * (n - 1) + 3
    q[iu], v[iu], v[ith] = 0.005, 0.001, 3.0
    f, _, _ = bit.evaluate(0.5, q, v)
    W = 4e6 * (0.005 - 0.001 - 0.5e-4) + 2e4 * (0.001 - 0.002)
    g = (0.78 + 0.22 * np.exp(-3.0)) * np.tanh(3.0 / 0.05)
    assert -f[iu] == pytest.approx(W, rel=1e-12)
    assert -f[ith] == pytest.approx(0.6 * 0.0762 * W * g, rel=1e-12)
    _fd_check(bit, 0.5, q, v, [iu, ith])
    q[iu] = -0.001           # above the rock surface: no force (the bit has bounced off)
    f, _, _ = bit.evaluate(0.5, q, v)
    assert f[iu] == 0.0 and f[ith] == 0.0


def test_rgd_depth_of_cut_uses_the_blade_delay():
    """Steady drilling at ROP V and spin Ω: d = 2πV/Ω (Richard et al. 2007, d = N × cut per blade);
    a bottom profile raised by Δ one blade pass ago (θ − 2π/N) raises W by ζεaNΔ, while the same
    change elsewhere in the history does nothing — the regenerative delay."""
    n, N, a, eps, zeta = 3, 4, 0.0762, 60e6, 0.6
    dt = 1e-3
    bit = RGDBit(n, N, a, eps, zeta, 60e6, 1.2e-3, 0.6, 0.05, 2e-5, 3.0, dt)
    omega, V = 2 * np.pi, 0.01
    bit.seed_history(0.0, 0.0, 0.0, omega, 2 * np.pi * V / omega)
    q, v = np.zeros(6 * n), np.zeros(6 * n)
    iu, ith = 6 * (n - 1), 6 * (n - 1) + 3
    # march 0.5 s of steady drilling through the history
    for k in range(1, 501):
        t = k * dt
        q[iu], q[ith] = V * t, omega * t
        bit.commit(t, q, v)
    t = 0.5005
    q[iu], q[ith], v[ith], v[iu] = V * t, omega * t, omega, V
    bit.evaluate(t, q, v)
    assert bit.last_depth == pytest.approx(2 * np.pi * V / omega, rel=1e-6)
    W0 = bit.last[0]
    tau = 2 * np.pi / (N * omega)                    # one blade pass: 0.25 s
    hist = bit.state_dict()
    for t_mod, expect in ((t - tau, zeta * eps * a * N * 1e-4), (t - 0.1, 0.0)):
        d = {k: val.copy() for k, val in hist.items()}
        near = np.abs(d["t"] - t_mod) < 0.02
        d["x"][near] -= 1e-4                          # a bump of the bottom profile
        bit.load_state(d)
        bit.evaluate(t, q, v)
        assert bit.last[0] - W0 == pytest.approx(expect, rel=1e-6, abs=1e-6)
    bit.load_state(hist)
    _fd_check(bit, t, q, v, [iu, ith], h=1e-8)


def test_velocity_weakening_gives_negative_damping():
    """The torque law falls from the static level μ_b to the kinetic level r μ_b as the bit
    speeds up: dT/dω < 0 above the regularization speed — the negative damping that feeds a
    torsional stick-slip cycle. The derivative used in the Jacobian matches finite differences."""
    from drillstring.transient.bitrock import weakening
    r, wc, wreg = 0.78, 1.0, 0.05
    om = np.linspace(0.3, 12.0, 60)
    g = np.array([weakening(w, r, wc, wreg)[0] for w in om])
    dg = np.array([weakening(w, r, wc, wreg)[1] for w in om])
    assert np.all(dg < 0)
    assert weakening(0.3, r, wc, wreg)[0] == pytest.approx((r + (1 - r) * np.exp(-0.3)) * np.tanh(6.0), rel=1e-12)
    assert weakening(50.0, r, wc, wreg)[0] == pytest.approx(r, rel=1e-9)
    assert weakening(-2.0, r, wc, wreg)[0] == pytest.approx(-weakening(2.0, r, wc, wreg)[0])
    h = 1e-6
    fd = np.array([(weakening(w + h, r, wc, wreg)[0] - weakening(w - h, r, wc, wreg)[0]) / (2 * h) for w in om])
    np.testing.assert_allclose(dg, fd, rtol=1e-6, atol=1e-9)
    assert np.all(np.diff(g) < 0)
