"""The soft string's element geometry near a 180° dogleg (issue 17): the dogleg angle and the
mean tangent in the stable form of ``well.trajectory``; an exactly reversed element stays finite."""
import numpy as np
import pytest

from drillstring.tnd.softstring import integrate


def one_element(dogleg_deg, w=0.0, tension=1000.0, length=1.0):
    """Tangents a → 180° − a about the horizontal (north): the mean tangent is exactly north,
    so the element's whole weight is normal to it and points along +TVD, the dogleg force
    T·β along −TVD (the tangent turns from down to up)."""
    a = np.radians(180.0 - dogleg_deg) / 2
    t = np.array([[np.sin(a), 0.0, np.cos(a)], [np.sin(a), 0.0, -np.cos(a)]])
    md = np.array([0.0, length])
    tvd = np.array([0.0, 0.0])
    force, torque, normal, extra = integrate(t, md, tvd, w, 0.0, 0.1, 0.0, 0.0, tension, 0.0)
    return normal[0], np.pi - 2 * a


@pytest.mark.parametrize("dogleg", [179.9999999, 150.0, 30.0])
def test_dogleg_force_is_tension_times_the_angle(dogleg):
    n, beta = one_element(dogleg)
    # 1e-12: β = 2 atan2(|Δt|, |Σt|) is exact to rounding at any angle
    assert n == pytest.approx(1000.0 * beta, rel=1e-12)


def test_weight_normal_to_the_mean_tangent_near_reversal():
    # at 179.9999999° the mean tangent (t_u + t_l)/|t_u + t_l| (|Σt| = 1.7e-9) is still exactly
    # north here, so N = |W − T β| (weight down, dogleg force up)
    n, beta = one_element(179.9999999, w=5000.0)
    assert n == pytest.approx(abs(5000.0 - 1000.0 * beta), rel=1e-12)


def test_exactly_reversed_element_is_finite():
    # t_u = −t_l: no mean tangent (the trajectory refuses such a survey); the kernel takes
    # the upper tangent instead of dividing by |t_u + t_l| = 0
    n, beta = one_element(180.0, w=5000.0)
    assert np.isfinite(n)
    assert n == pytest.approx(1000.0 * np.pi, rel=1e-12)   # upper tangent vertical: weight axial
