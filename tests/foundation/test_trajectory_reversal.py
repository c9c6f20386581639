"""Minimum curvature as the dogleg approaches 180° (issue 17): exact arcs, and the exactly
reversed leg refused with a typed error naming the station."""
import numpy as np
import pytest

from drillstring.errors import CaseError
from drillstring.well.trajectory import Trajectory

L = 30.0


def symmetric_arc(dogleg_deg, azi_deg=0.0):
    """Inclination a → 180° − a at one azimuth: a plane arc of angle β = 180° − 2a whose exact
    positions are closed forms (inc(s) = a + β s/L): N_h(s) = L/β (cos a − cos(a + βs/L)),
    TVD(s) = L/β (sin(a + βs/L) − sin a). The tangents' sum 2 sin a (cos φ, sin φ, 0) has no
    cancellation, so the survey itself is exact to rounding (module docstring of the trajectory)."""
    a = np.radians(180.0 - dogleg_deg) / 2.0
    phi = np.radians(azi_deg)
    beta = np.pi - 2.0 * a
    traj = Trajectory([1000.0, 1000.0 + L], [a, np.pi - a], [phi, phi])

    def exact(s):
        # cos a − cos(a + δ) = 2 sin(a + δ/2) sin(δ/2), sin(a + δ) − sin a = 2 cos(a + δ/2) sin(δ/2):
        # the product forms keep the reference exact for tiny β too
        half = 0.5 * beta * s / L
        r = 2.0 * L / beta * np.sin(half)
        horiz = r * np.sin(a + half)
        return np.stack([horiz * np.cos(phi), horiz * np.sin(phi), r * np.cos(a + half)], axis=-1)
    return traj, exact, beta


@pytest.mark.parametrize("dogleg", [179.9999999, 179.99, 120.0, 1e-6])
@pytest.mark.parametrize("azi", [0.0, 37.0])
def test_arc_positions_exact_near_reversal(dogleg, azi):
    traj, exact, beta = symmetric_arc(dogleg, azi)
    # the old tan(β/2) form gave a 2.7e8 m step at 179.9999999° (β = 2 asin(chord/2) rounded to π)
    # 1e-9 m (the bound): positions of ~20 m carry rounding of a few 1e-15 m, the angles
    # of the survey are exact in this symmetric set-up
    assert np.max(np.abs(traj.xyz[1] - traj.xyz[0] - exact(L))) < 1e-9
    assert traj.dls[1] * L == pytest.approx(beta, rel=1e-12)    # 2 atan2 form: exact dogleg
    s = np.linspace(0.0, L, 13)
    pts = traj.at(1000.0 + s)
    assert np.max(np.abs(pts.xyz - traj.xyz[0] - exact(s))) < 1e-9
    # tangents along the arc: unit, and the derivative of the exact position
    got = np.arctan2(np.hypot(*pts.tangent[:, :2].T), pts.tangent[:, 2])   # inclination, any angle
    want = (np.pi - beta) / 2 + beta * s / L
    assert np.max(np.abs(got - want)) < 1e-12
    assert np.allclose(np.linalg.norm(pts.tangent, axis=1), 1.0, atol=1e-14)


def test_length_of_arc_is_kept_near_reversal():
    # a half circle: the chord is 2L/π of the arc length, never longer than the arc
    traj, _, beta = symmetric_arc(179.9999999)
    chord = np.linalg.norm(traj.xyz[1] - traj.xyz[0])
    assert chord == pytest.approx(2 * L / beta * np.sin(beta / 2), rel=1e-13)
    assert chord == pytest.approx(2 * L / np.pi, rel=1e-9)     # 1e-7° short of 180°: 6e-10 longer
    assert chord < L


@pytest.mark.parametrize("inc,azi", [
    ((0.0, 180.0), (0.0, 0.0)),          # straight down, then straight up
    ((10.0, 170.0), (0.0, 180.0)),       # any inclined tangent, reversed
    ((90.0, 90.0), (45.0, 225.0)),       # horizontal, turned back on itself
])
def test_exactly_reversed_leg_is_refused_naming_the_station(inc, azi):
    # the minimum-curvature arc between antiparallel tangents is not unique: refuse it
    # (before: a 27 m step with an impossible chord)
    with pytest.raises(CaseError) as e:
        Trajectory.from_degrees([0.0, 100.0, 100.0 + L], [inc[0], inc[0], inc[1]], [azi[0], azi[0], azi[1]])
    assert e.value.field == "survey[2]"
    assert "180" in str(e.value)


def test_existing_wells_unchanged_by_the_stable_form():
    # the rewritten step equals L·RF·(t1+t2)/2 to rounding on an ordinary 3-D well
    md = np.array([0.0, 500.0, 800.0, 1200.0, 1500.0, 2000.0])
    inc = np.radians([0.0, 0.0, 25.0, 60.0, 88.0, 92.0])
    azi = np.radians([0.0, 0.0, 350.0, 10.0, 40.0, 41.0])
    traj = Trajectory(md, inc, azi)
    t = np.stack([np.sin(inc) * np.cos(azi), np.sin(inc) * np.sin(azi), np.cos(inc)], axis=1)
    beta = np.arccos(np.clip(np.sum(t[:-1] * t[1:], axis=1), -1, 1))
    rf = np.where(beta > 1e-8, 2 / np.maximum(beta, 1e-300) * np.tan(beta / 2), 1.0)
    ref = np.cumsum(0.5 * np.diff(md)[:, None] * rf[:, None] * (t[:-1] + t[1:]), axis=0)
    # 1e-8 m: the arccos reference itself is good to ~1e-8 rad at the smallest doglegs here
    assert np.max(np.abs(traj.xyz[1:] - ref)) < 1e-8
