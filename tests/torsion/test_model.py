"""The torsional finite-element model against closed forms (validation README section 4) and its
tangents, boundaries and steady states."""
import numpy as np
import pytest
import scipy.linalg as sla
from scipy.optimize import brentq

from drillstring.errors import CaseError
from drillstring.integrators import CentralDifference, GeneralizedAlpha, NewtonOptions
from drillstring.torsion import (ImposedSpeed, PITopDrive, SoftStringFriction, SpeedRamp,
                                 TorsionModel, model_from_segments, simulate, string_from_arrays)
from drillstring.torsion.analysis import breakoff_torque_estimate

G, RHO, L = 79.3e9, 7850.0, 3000.0
OD, ID = 0.127, 0.10861                    # 5 in x 4.276 in drill pipe
C_T = np.sqrt(G / RHO)


def pipe_model(n, bit_inertia=0.0, mass="consistent", top=None, mu=0.0, inc=0.0, length=L,
               f_rat=0.65, viscous=0.0):
    md = np.linspace(0.0, length, n + 1)
    s = string_from_arrays(md, OD, ID, G, RHO, np.full(n + 1, inc), mu, viscous_damping=viscous)
    top = ImposedSpeed(SpeedRamp(0.0)) if top is None else top
    return TorsionModel(s, SoftStringFriction(mu=mu, f_rat=f_rat), top, mass=mass,
                        bit_inertia=bit_inertia)


def frequencies(model, k=3):
    z = np.zeros(model.n_dof)
    w2 = sla.eigvalsh(model.tangent_stiffness(0.0, z, z).toarray(), model.mass().toarray())
    return np.sqrt(w2[:k]) / (2 * np.pi)


def test_fixed_free_frequencies_converge_at_second_order():
    exact = (2 * np.arange(1, 4) - 1) * C_T / (4 * L)
    # README section 4 prints 0.2649, 0.7946, 1.3243 Hz
    np.testing.assert_allclose(exact, [0.2649, 0.7946, 1.3243], atol=5e-5)
    errs = np.array([np.abs(frequencies(pipe_model(n)) / exact - 1) for n in (20, 40, 80)])
    slopes = np.log(errs[:-1] / errs[1:]) / np.log(2.0)
    # linear elements with consistent mass: error ~ (k h)^2 / 24, slope 2; 0.05 for the O(h^4) rest
    np.testing.assert_allclose(slopes, 2.0, atol=0.05)
    assert errs[-1].max() < 1e-3               # (5 pi / 2 / 80)^2 / 24 = 4e-4 for the 3rd mode


def test_bit_inertia_frequency():
    J = np.pi / 32 * (OD ** 4 - ID ** 4)
    ratio = RHO * J * L / 600.0
    x = brentq(lambda x: x * np.tan(x) - ratio, 1e-6, np.pi / 2 - 1e-9)
    f1 = x * C_T / (2 * np.pi * L)
    assert f1 == pytest.approx(0.10691, abs=5e-6)          # README section 4
    # 100 elements: the first mode is resolved to (x h / L)^2 / 24 ~ 1e-6
    assert frequencies(pipe_model(100, bit_inertia=600.0), 1)[0] == pytest.approx(f1, rel=1e-5)


def test_central_difference_limit_is_the_element_transit_time():
    m = pipe_model(60, mass="lumped")
    # lumped uniform chain: omega_max -> 2 c / h (1 - O(1/n^2)); dt_crit = 2/omega_max >= h / c
    h = L / 60
    dt = CentralDifference().stable_step(m, 0.0, np.zeros(m.n_dof), np.zeros(m.n_dof))
    assert h / C_T <= dt <= 1.001 * h / C_T


def _pi_model(f_rat=0.6):
    lengths, od, id_ = [800.0, 300.0, 60.0], [0.1397, 0.127, 0.1651], [0.1086, 0.1016, 0.0714]
    friction = SoftStringFriction(0.3, f_rat, 1.5)
    top = PITopDrive(1500.0, 3e4, 5e4, SpeedRamp(5.0, 2.0, "linear"), torque_limit=2.5e4)
    return model_from_segments(lengths, od, id_, 70e9, 7850.0, [0, 300, 1200],
                               np.radians([0, 10, 70]), friction, top, max_element=40.0,
                               viscous_rate=0.1)


def test_tangents_match_finite_differences():
    m = _pi_model()
    rng = np.random.default_rng(5)
    n = m.n_dof
    q = np.cumsum(rng.uniform(0.0, 0.3, n))
    # speeds spread over stick, transition and slip, none on a kink of the smoothstep
    v = rng.choice([0.004, -0.01, 0.6, 1.4, 1.45, 3.0, -2.0], n) + rng.uniform(-1e-3, 1e-3, n)
    t = 1.3
    K = m.tangent_stiffness(t, q, v).toarray()
    C = m.tangent_damping(t, q, v).toarray()
    h = 1e-6
    Kfd = np.column_stack([(m.force(t, q + h * e, v) - m.force(t, q - h * e, v)) / (2 * h)
                           for e in np.eye(n)])
    Cfd = np.column_stack([(m.force(t, q, v + h * e) - m.force(t, q, v - h * e)) / (2 * h)
                           for e in np.eye(n)])
    # central differences on forces of ~1e4 N*m with h = 1e-6: round-off ~1e-12*1e4/1e-6 = 1e-2
    np.testing.assert_allclose(K, Kfd, rtol=1e-6, atol=0.05)
    np.testing.assert_allclose(C, Cfd, rtol=1e-5, atol=0.05)
    S = m.iteration_matrix(t, q, v, 3.0, 5.0, 0.7).toarray()
    np.testing.assert_allclose(S, 3.0 * m.mass().toarray() + 5.0 * C + 0.7 * K, rtol=1e-13, atol=1e-9)


def test_steady_sliding_torque_is_friction_plus_viscous():
    """Imposed 4 rad/s in a horizontal hole: steady surface torque and a linear torque profile."""
    length, n, rate = 1000.0, 40, 2.0
    J = np.pi / 32 * (OD ** 4 - ID ** 4)
    m = pipe_model(n, mu=0.25, inc=np.pi / 2, length=length, f_rat=0.8,
                   viscous=RHO * J * rate, top=ImposedSpeed(SpeedRamp(4.0, 0.5)))
    r = simulate(m, 12.0, 0.01, profile_every=100)
    cap = breakoff_torque_estimate(m.string) / length            # static N*m per metre
    per_metre = 0.8 * cap + RHO * J * rate * 4.0                 # kinetic + viscous
    # the lowest mode (0.66 Hz) decays as exp(-rate t / 2): e^-12 after 12 s; tanh(4/0.015) = 1
    assert r.surface_torque[-1] == pytest.approx(per_metre * length, rel=1e-4)
    x_mid = 0.5 * (m.string.node_md[:-1] + m.string.node_md[1:])
    # element torque is the mean over the element of a linear profile, exact at midpoints, up to
    # the nodal (trapezoidal) lumping of the friction: O(h / L) at the free end, 1e-3 overall
    np.testing.assert_allclose(r.torque[-1], per_metre * (length - x_mid), rtol=0,
                               atol=1e-3 * per_metre * length)


def test_pi_drive_reaches_set_point_and_torque_limit_stalls_it():
    m = _pi_model(f_rat=1.0)        # no velocity weakening: the string settles into sliding
    r = simulate(m, 30.0, 0.02)
    # integral action: no steady speed error once the oscillation (damped at 0.1/s) has decayed
    assert r.top_speed[-1] == pytest.approx(5.0, abs=0.02)
    tau_m = breakoff_torque_estimate(m.string)
    assert tau_m < 2.5e4                                     # the limit is not reached here
    stalled = TorsionModel(m.string, m.friction,
                           PITopDrive(1500.0, 3e4, 5e4, SpeedRamp(5.0, 2.0, "linear"),
                                      torque_limit=0.5 * tau_m))
    r2 = simulate(stalled, 30.0, 0.02)
    # the drive cannot break the string free: torque pinned at the (smooth) limit, 1e-3 below it
    # at a PI demand 20x the limit (x (1 + 20^8)^(-1/8) = 0.99999...)
    assert r2.surface_torque[-1] == pytest.approx(0.5 * tau_m, rel=1e-3)
    assert abs(r2.bit_speed[-1]) < 0.05


def test_imposed_speed_equals_very_stiff_top_drive():
    """The imposed-speed reaction equals the motor torque of a stiff PI drive with tiny inertia."""
    # no velocity weakening (f_rat = 1): no stick-slip, whose timing would amplify tiny differences
    friction = SoftStringFriction(0.3, 1.0, 1.5)
    common = dict(lengths=[1500.0], od=OD, id=ID, G=G, rho=RHO, survey_md=[0, 1500],
                  survey_inc=np.radians([0, 80]), friction=friction, max_element=50.0,
                  viscous_rate=0.2)
    ramp = SpeedRamp(3.0, 1.0)
    a = model_from_segments(top=ImposedSpeed(ramp), **common)
    b = model_from_segments(top=PITopDrive(1e-3, 5e6, 5e8, ramp), **common)
    solver = GeneralizedAlpha.chung_hulbert(0.8, newton=NewtonOptions(reuse_factorization=False))
    ra, rb = simulate(a, 6.0, 0.005, solver), simulate(b, 6.0, 0.005, solver)
    # the PI loop follows the set point to ~tau/kp = 1e-3 rad/s; torques differ by kp-scaled lag
    np.testing.assert_allclose(ra.top_speed, rb.top_speed, atol=5e-3)
    np.testing.assert_allclose(ra.surface_torque[200:], rb.surface_torque[200:],
                               atol=0.02 * np.abs(ra.surface_torque).max())


@pytest.mark.parametrize("call,field", [
    (lambda: string_from_arrays([0, 10, 5], OD, ID, G, RHO, 0.0, 0.3), "torsion.md"),
    (lambda: string_from_arrays([0, 10], 0.1, 0.2, G, RHO, 0.0, 0.3), "torsion.od/id"),
    (lambda: string_from_arrays([0, 10], OD, ID, G, RHO, 0.0, -0.3), "torsion.mu"),
    (lambda: PITopDrive(-1.0, 1.0, 1.0, SpeedRamp(1.0)), "top_drive.inertia"),
    (lambda: SpeedRamp(1.0, -2.0), "top_drive.ramp_time"),
    (lambda: pipe_model(4, mass="diagonal"), "torsion.mass"),
    (lambda: simulate(pipe_model(4), 1.0, 0.0), "dt"),
])
def test_bad_input_is_a_case_error(call, field):
    with pytest.raises(CaseError, match=field.replace(".", r"\.")):
        call()
