"""The regularized soft-string friction law: levels, symmetry, derivative, input checks."""
import numpy as np
import pytest

from drillstring.errors import CaseError
from drillstring.torsion import SoftStringFriction, friction_torque, static_capacity_per_metre


def test_static_and_kinetic_levels():
    law = SoftStringFriction(mu=0.3, f_rat=0.65, omega_c=1.5)
    cap = np.full(4, 7.0)
    tau, _ = friction_torque(np.array([0.5, 1.3, 1.5, 4.0]), cap, law)
    # above 100 omega_reg tanh is 1 to 1e-40: static level below omega_c - width, kinetic above
    np.testing.assert_allclose(tau, [7.0, 7.0, 0.65 * 7.0, 0.65 * 7.0], rtol=1e-12)
    # inside the transition (1.35 to 1.5 rad/s) the level lies between the two
    mid, _ = friction_torque(np.array([1.425]), cap[:1], law)
    assert 0.65 * 7.0 < mid[0] < 7.0
    assert mid[0] == pytest.approx(7.0 * (0.65 + 0.35 * 0.5), rel=1e-12)   # smoothstep(1/2) = 1/2


def test_stribeck_shape_and_regularization():
    law = SoftStringFriction(mu=0.3, f_rat=0.5, omega_c=2.0, shape="stribeck", omega_reg=0.02)
    tau, _ = friction_torque(np.array([2.0, 0.02, 0.0]), np.ones(3), law)
    assert tau[0] == pytest.approx(0.5 + 0.5 * np.exp(-1.0), rel=1e-12)
    assert tau[1] == pytest.approx(np.tanh(1.0) * (0.5 + 0.5 * np.exp(-1e-4)), rel=1e-12)
    assert tau[2] == 0.0


@pytest.mark.parametrize("shape", ["threshold", "stribeck"])
def test_odd_and_derivative_matches_finite_differences(shape):
    law = SoftStringFriction(mu=0.3, f_rat=0.6, omega_c=1.5, shape=shape)
    w = np.concatenate([np.linspace(-5, 5, 401), [0.003, -0.01, 1.36, 1.49]])
    cap = np.linspace(1.0, 9.0, w.size)
    tau, dtau = friction_torque(w, cap, law)
    tau_neg, _ = friction_torque(-w, cap, law)
    np.testing.assert_allclose(tau_neg, -tau, rtol=0, atol=1e-14)
    h = 1e-7
    fd = (friction_torque(w + h, cap, law)[0] - friction_torque(w - h, cap, law)[0]) / (2 * h)
    # central differences: O(h^2 tau''') truncation; tau'' is up to ~cap/omega_reg^2 = 4e4*cap
    # near zero, so 1e-5 of the largest slope is the round-off + truncation level
    np.testing.assert_allclose(dtau, fd, rtol=1e-5, atol=1e-5 * np.abs(fd).max())


def test_capacity_is_the_published_formula():
    # mu g sin(alpha) rho A r_o for the Well B drill pipe at 60 deg (N*m/m), written out by hand
    A = np.pi / 4 * (0.146529 ** 2 - 0.123024 ** 2)
    expected = 0.3 * 9.80665 * np.sin(np.pi / 3) * 7850.0 * A * 0.146529 / 2
    got = static_capacity_per_metre(0.3, np.pi / 3, 7850.0, A, 0.146529 / 2)
    assert got == pytest.approx(expected, rel=1e-15)
    assert got == pytest.approx(7.29, abs=0.01)


@pytest.mark.parametrize("kwargs,field", [
    (dict(f_rat=0.0), "friction.f_rat"), (dict(f_rat=1.2), "friction.f_rat"),
    (dict(omega_c=-1.0), "friction.omega_c"), (dict(mu=-0.1), "friction.mu"),
    (dict(width=2.0), "friction.width"), (dict(omega_reg=1.5), "friction.omega_reg"),
    (dict(shape="coulomb"), "friction.shape")])
def test_bad_friction_input_is_a_case_error(kwargs, field):
    with pytest.raises(CaseError, match=field.replace(".", r"\.")):
        SoftStringFriction(**kwargs)
