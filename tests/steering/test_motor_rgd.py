"""The RGD depth-of-cut bit law driven by a motor (transient/build.py RotorRGDBit): the blade
history and its delay follow the bit's total angle (string + rotor), the torque acts on the
housing (the bit node), and with the rotor at zero it is the plain law."""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.case.loader import case_from_dict
from drillstring.transient.bitrock import RGDBit
from drillstring.transient.build import RotorRGDBit, rgd_bit_of
from drillstring.transient.run import prepare, run_transient

NN = 3                                       # nodes of a bare bit term (only the bit node's DOFs count)
ARGS = (NN, 4, 0.108, 60e6, 0.6, 60e6, 1.2e-3, 0.6, 0.05, 2e-5, 2.0, 1e-3)   # spec defaults, a = 108 mm
IU, ITH = 6 * (NN - 1), 6 * (NN - 1) + 3


def _drive(bit, omega_s, rop, t_end, dt=1e-3):
    """Commit steady drilling on the bit node: θx = ω_s t, u = ROP t; returns the last (t, q, v)."""
    q, v = np.zeros(6 * NN), np.zeros(6 * NN)
    v[IU], v[ITH] = rop, omega_s
    bit.seed_history(0.0, 0.0, 0.0, omega_s, 2 * np.pi * rop / (omega_s + getattr(bit, "rotor", 0.0)))
    for t in np.arange(1, int(round(t_end / dt)) + 1) * dt:
        q[IU], q[ITH] = rop * t, omega_s * t
        bit.commit(t, q, v)
    return t, q, v


@pytest.mark.parametrize("rotor_rpm", [0.0, 180.0])
def test_blade_delay_follows_the_total_speed(rotor_rpm):
    """Steady drilling at ROP r with the housing at ω_s and the rotor at Ω_r: a blade meets the bottom
    the previous blade cut a delay τ = 2π/(N (ω_s + Ω_r)) earlier, so the depth per blade is
    d/N = r τ (closed form); the plain law at the housing's speed alone would give 2π r/(N ω_s)."""
    omega_s, rotor = 2 * np.pi, rotor_rpm * np.pi / 30          # 60 rpm string
    rop = 20.0 / 3600                                          # 20 m/h
    bit = RotorRGDBit(*ARGS, rotor_speed=rotor)
    t, q, v = _drive(bit, omega_s, rop, 1.0)
    f, K, C = bit.evaluate(t, q, v)
    tau = 2 * np.pi / (bit.N * (omega_s + rotor))
    # linear interpolation of a linear history is exact: round-off only
    assert bit.last_depth / bit.N == pytest.approx(rop * tau, rel=1e-9)
    # W and T are the law's at that depth and the bit's total speed; T acts on θx of the bit node
    # (the housing: the reactive torque, equal and opposite to the torque the rotor gives the bit)
    W, T = RGDBit.wob_tob(bit, bit.last_depth, omega_s + rotor)[:2]
    assert W > 0 and T > 0
    assert f[IU] == pytest.approx(-W, rel=1e-12) and f[ITH] == pytest.approx(-T, rel=1e-12)
    assert np.count_nonzero(f) == 2


def test_rotor_at_zero_is_the_plain_law():
    """RotorRGDBit with Ω_r = 0 commits the same history and returns the same force and Jacobians as
    RGDBit (bit for bit), on an unsteady motion."""
    a, b = RGDBit(*ARGS), RotorRGDBit(*ARGS, rotor_speed=0.0)
    for bit in (a, b):
        bit.seed_history(0.0, 0.0, 0.0, 2 * np.pi, 1e-3)
    rng = np.random.default_rng(4)
    q, v = np.zeros(6 * NN), np.zeros(6 * NN)
    for k in range(1, 300):
        t = k * 1e-3
        v[IU], v[ITH] = 5e-3 * (1 + 0.5 * rng.standard_normal()), 2 * np.pi * (1 + 0.3 * np.sin(20 * t))
        q[IU] += v[IU] * 1e-3
        q[ITH] += v[ITH] * 1e-3
        fa, Ka, Ca = a.evaluate(t, q, v)
        fb, Kb, Cb = b.evaluate(t, q, v)
        assert np.array_equal(fa, fb)
        for ma, mb in ((Ka, Kb), (Ca, Cb)):      # None: no entries
            assert (ma is None and mb is None) or np.array_equal(ma.toarray(), mb.toarray())
        a.commit(t, q, v)
        b.commit(t, q, v)
    assert np.array_equal(a.state_dict()["p"], b.state_dict()["p"])


def test_jacobian_against_finite_differences():
    """K = ∂f/∂q of the rotor law (f = (−W, −T)) by central differences (the delayed angle's slope enters ∂W/∂θx)."""
    bit = RotorRGDBit(*ARGS, rotor_speed=3 * np.pi)
    t, q, v = _drive(bit, 2 * np.pi, 20.0 / 3600, 0.5)
    # a wavy history (the slope term matters): shift the last second's positions by a sine
    n = bit._n
    bit._x[:n] += 2e-4 * np.sin(40 * bit._p[:n])
    _, K, _ = bit.evaluate(t, q, v)
    K = K.toarray()
    for j in (IU, ITH):
        h = 1e-7 if j == IU else 1e-6
        qp, qm = q.copy(), q.copy()
        qp[j] += h
        qm[j] -= h
        fd = (bit.evaluate(t, qp, v)[0] - bit.evaluate(t, qm, v)[0]) / (2 * h)
        # central differences: O(h²) truncation over a piecewise-linear history, far below 1e-4
        np.testing.assert_allclose(K[[IU, ITH], j], fd[[IU, ITH]], rtol=1e-4, atol=1e-6 * np.abs(fd).max())


def _straight_rgd_case(make_case):
    """A straight BHA (no motor) drilling with the RGD law: the plain-law reference."""
    case = make_case(inc_deg=30.0)
    data = case.model_dump(by_alias=True)
    comps = data["string"]["component"]
    i = next(k for k, c in enumerate(comps) if c["kind"] == "motor")
    comps[i] = {"kind": "drill_collar", "od": comps[i]["od"], "id": comps[i]["id"], "length": comps[i]["length"]}
    data["simulation"] = {"bit": {"law": "rgd", "history": "1 s"}, "dt": "1 ms", "duration": "0.04 s",
                          "output": {"snapshot_interval": "0.04 s"}}
    return case_from_dict(data)


def _with_bit(prep, bit):
    """prep with its bit term replaced (the model's extra terms too)."""
    prep.model.extra_terms = tuple(bit if t is prep.bit else t for t in prep.model.extra_terms)
    prep.bit = bit
    return prep


def test_fe_run_with_the_rotor_at_zero_equals_the_plain_run(make_case, tmp_path):
    """Through the FE transient: the run with RotorRGDBit(Ω_r = 0) repeats the plain RGD run (same
    history, same bit depth to round-off: the wrapper changes nothing but the angle and speed)."""
    import xarray as xr
    case = _straight_rgd_case(make_case)
    runs = {}
    for name in ("plain", "rotor0"):
        prep = prepare(case)
        assert type(prep.bit) is RGDBit
        if name == "rotor0":
            b = prep.spec.bit
            assert type(rgd_bit_of(prep.mesh.n_nodes, b, prep.info["bit_radius"], prep.spec.dt, 0.0)) is RGDBit
            new = RotorRGDBit(prep.mesh.n_nodes, b.blades, prep.info["bit_radius"], b.epsilon, b.zeta, b.sigma,
                              b.wear_flat, b.mu_gamma, b.omega_reg, b.d_smooth, b.history, prep.spec.dt,
                              rotor_speed=0.0)
            new.load_state(prep.bit.state_dict())
            prep = _with_bit(prep, new)
        path = run_transient(case, tmp_path / f"{name}.nc", prepared=prep)
        runs[name] = (xr.open_dataset(path, engine="h5netcdf").load(), prep.bit.state_dict())
    (a, ha), (b, hb) = runs["plain"], runs["rotor0"]
    np.testing.assert_array_equal(ha["p"], hb["p"])
    np.testing.assert_array_equal(ha["x"], hb["x"])
    np.testing.assert_array_equal(a["wob"].values, b["wob"].values)


def test_fe_run_with_a_rotor_keeps_the_history_on_the_total_angle(make_case, tmp_path):
    """Through the FE transient with the rotor at 180 rpm: the blade history's angle is the bit node's
    θx plus Ω_r t at every committed step, the footage observer's angle grows as ∫(θ̇x + Ω_r) dt,
    and the bit's torque, applied on the housing's θx, is the law's at the total speed."""
    import xarray as xr
    from drillstring.post.steering_transient import BitFootageObserver
    case = _straight_rgd_case(make_case)
    prep = prepare(case)
    b, rotor = prep.spec.bit, 180 * np.pi / 30
    nn = prep.mesh.n_nodes
    bit = rgd_bit_of(nn, b, prep.info["bit_radius"], prep.spec.dt, rotor)
    assert isinstance(bit, RotorRGDBit)
    qf, _, _ = prep.model.expand(prep.q0)
    bit.seed_history(0.0, qf[6 * (nn - 1)], qf[6 * (nn - 1) + 3], prep.info["omega"], bit.depth_for(prep.info["wob_target"]))
    prep = _with_bit(prep, bit)
    from drillstring.transient.observe import Observer

    class Housing(Observer):          # the bit node's θx at every accepted step
        name = "housing_test"

        def __init__(self):
            self.t, self.theta = [], []

        def step(self, s, writer):
            self.t.append(s.t)
            self.theta.append(float(s.qf[6 * (nn - 1) + 3]))

    housing = Housing()
    path = run_transient(case, tmp_path / "rotor.nc", prepared=prep, observers=[BitFootageObserver(prep), housing])
    ds = xr.open_dataset(path, engine="h5netcdf").load()
    h = bit.state_dict()
    k = len(housing.t)
    assert k >= 30
    # every committed angle is the bit node's θx plus the rotor's turn Ω_r t (round-off; the
    # history is monotone and the bit turns forward here, so max() changes nothing)
    np.testing.assert_allclose(h["t"][-k:], housing.t, atol=1e-12)
    np.testing.assert_allclose(h["p"][-k:], np.array(housing.theta) + rotor * np.array(housing.t), rtol=0, atol=1e-9)
    t_end = housing.t[-1]
    # the observer's angle: ∫ (housing spin + rotor) dt; trapezoid error over 40 smooth steps ≪ 1e-3 rad
    t, spin = ds["time"].values, ds["bit_spin"].values
    integ = np.concatenate([[0.0], np.cumsum(0.5 * (spin[1:] + spin[:-1]) * np.diff(t))]) + rotor * t
    ang = ds["bit_angle"].values
    np.testing.assert_allclose(ang - ang[0], integ, atol=1e-3)
    assert ang[-1] - ang[0] > 0.9 * (prep.info["omega"] + rotor) * t_end      # the rotor does turn the bit
    # the torque on bit written by the run is the law's at the total speed (same depth of cut)
    W, T = RGDBit.wob_tob(bit, bit.last_depth, float(spin[-1]) + rotor)[:2]
    assert float(ds["bit_wob"].values[-1]) == pytest.approx(W, rel=1e-9)
    assert bit.last[1] == pytest.approx(T, rel=1e-9)


def test_dominant_period_of_a_sampled_line():
    """The FFT peak (parabolic refinement) finds a 0.163 s line under a ramp and a weaker harmonic."""
    from drillstring.post.steering_transient import dominant_period
    t = np.arange(0.0, 1.5, 1e-3)
    y = 3.0 * t + np.sin(2 * np.pi * t / 0.163) + 0.3 * np.sin(2 * np.pi * t / 0.05)
    # ~9 periods in the window: the Hann peak's parabola is good to about 1 %
    assert dominant_period(t, y) == pytest.approx(0.163, rel=0.01)
