"""Steering force over one revolution (seed 004 eqs. 10–14) from the static FE at N toolfaces."""
from __future__ import annotations

import math

import numpy as np
import pytest

from drillstring.post.steering import SideForces, decompose, static_sweep, summarize, toolfaces


def test_equations_10_to_14_by_hand():
    """Eqs. 10–14 on four samples worked by hand."""
    f = SideForces(np.radians([0, 90, 180, 270]), np.array([3.0, 0.0, -1.0, 0.0]), np.array([0.0, 2.0, 0.0, -1.0]))
    fx, fy = decompose(f.side_force, f.direction)
    np.testing.assert_allclose(fy, [3, 0, -1, 0], atol=1e-12)
    np.testing.assert_allclose(fx, [0, 2, 0, -1], atol=1e-12)
    s = summarize(f)
    assert s.build_total == pytest.approx(2.0) and s.walk_total == pytest.approx(1.0)
    assert s.build_mean == pytest.approx(3 / 4) and s.drop_mean == pytest.approx(1 / 4)
    assert s.resultant == pytest.approx(math.sqrt(5) / 4)
    assert math.degrees(s.direction) == pytest.approx(math.degrees(math.atan2(1, 2)))
    # a resultant to the left and down lands in the third quadrant (atan2, not arctan)
    s2 = summarize(SideForces(np.zeros(1), np.array([-1.0]), np.array([-1.0])))
    assert math.degrees(s2.direction) == pytest.approx(225.0)


def test_straight_bha_in_vertical_hole_has_no_steering_force(make_case):
    """No bend, vertical straight hole: nothing pushes the bit sideways at any WOB."""
    for wob in ("20 kN", "100 kN"):
        case = make_case(inc_deg=0.0, bend_deg=0.0, wob=wob)
        s = summarize(static_sweep(case, 8))
        # 1e-6 N: round-off of the solve against forces of order 1e4 N elsewhere in the string
        assert s.side_max < 1e-6 and s.resultant < 1e-6


def test_straight_bha_in_inclined_hole_has_one_side_force(make_case):
    """No bend at 30°: the same side force at every toolface (the toolface of no bend means
    nothing), so the resultant is that force, at any WOB (its sign, build or drop, is the BHA's:
    here the collars sagging on the low side above the stabilizer lift the bit a little)."""
    for wob in ("20 kN", "100 kN"):
        f = static_sweep(make_case(inc_deg=30.0, bend_deg=0.0, wob=wob), 8)
        s = summarize(f)
        # 1e-6 relative: only the solve's tolerance separates the toolfaces
        np.testing.assert_allclose(f.side_force, f.side_force[0], rtol=1e-6)
        assert s.resultant == pytest.approx(s.side_mean, rel=1e-6)
        assert s.resultant > 10.0       # N: gravity across an inclined hole does push the bit


def test_bend_in_vertical_hole_points_where_the_bend_points(make_case):
    """Vertical hole, no friction direction across the hole (sliding): the side force at a toolface
    points to that toolface (symmetry), with the same magnitude at every toolface."""
    case = make_case(inc_deg=0.0)
    f = static_sweep(case, 8, sliding=True)
    # 1e-6 relative / 1e-4 rad: the solve's tolerance; the hole has no preferred direction
    np.testing.assert_allclose(f.side_force, f.side_force[0], rtol=1e-6)
    ang = np.angle(np.exp(1j * (f.direction - f.toolface)))
    np.testing.assert_allclose(ang, 0.0, atol=1e-4)
    assert f.build[0] > 1e3        # the bend at toolface 0 pushes the bit to the high side
    s = summarize(f)
    assert s.resultant < 1e-6 * s.side_mean   # swept round a symmetric hole it cancels


def test_walk_vanishes_for_a_symmetric_sweep_in_a_plane_well(make_case):
    """Inclined straight hole (no azimuth change), sliding: toolfaces θ and −θ mirror each other
    about the vertical plane, so build is even, walk odd, and Σ walk = 0 (direction 0° or 180°)."""
    f = static_sweep(make_case(inc_deg=30.0), 8, sliding=True)
    b, w = f.build, f.walk
    mirror = (-np.arange(8)) % 8
    scale = f.side_force.max()
    # 1e-6 of the largest force: solve tolerance
    np.testing.assert_allclose(b, b[mirror], atol=1e-6 * scale)
    np.testing.assert_allclose(w, -w[mirror], atol=1e-6 * scale)
    s = summarize(f)
    assert abs(s.walk_total) < 1e-5 * scale
    assert min(abs(math.degrees(s.direction)), abs(math.degrees(s.direction) - 180)) < 1e-3


def test_rotating_friction_makes_the_bit_walk(make_case):
    """Rotating (clockwise from above) the wall friction at the stabilizer and the bit's neighbours
    adds a side force across the bend plane: the rotating sweep has a walk the sliding one lacks."""
    case = make_case(inc_deg=30.0)
    s_rot = summarize(static_sweep(case, 8))
    s_sl = summarize(static_sweep(case, 8, sliding=True))
    assert abs(s_sl.walk_total) < 1e-5 * s_sl.side_mean
    assert abs(s_rot.walk_resultant) > 100 * abs(s_sl.walk_resultant)


def test_periodic_and_converging_in_n(make_case):
    """2π-periodic, and the mean over N toolfaces converges as N grows (8, 36, 72)."""
    case = make_case(inc_deg=30.0)
    f = static_sweep(case, np.array([0.0, 2 * np.pi, 0.3, 0.3 + 2 * np.pi]))
    # 1e-6 relative: the same equilibrium, up to the solve's tolerance
    assert f.side_force[1] == pytest.approx(f.side_force[0], rel=1e-6)
    assert f.side_force[3] == pytest.approx(f.side_force[2], rel=1e-6)
    s = {n: summarize(static_sweep(case, n)) for n in (8, 36, 72)}
    for attr in ("side_mean", "resultant"):
        e8 = abs(getattr(s[8], attr) - getattr(s[72], attr))
        e36 = abs(getattr(s[36], attr) - getattr(s[72], attr))
        # a smooth periodic function: the N-point mean converges fast; 1 % at N = 36 at most
        assert e36 <= e8 + 1e-9 * s[72].side_mean
        assert e36 <= 0.01 * max(getattr(s[72], attr), 1e-3 * s[72].side_mean)
    # build-up / drop-off means average the positive part of F_y, kinked where F_y = 0: the
    # N-point mean then errs by O(|F| h²) (h = 2π/N, not monotonically in N); bound |F| h²/4
    for n in (8, 36):
        h = 2 * np.pi / n
        for attr in ("build_mean", "drop_mean"):
            assert abs(getattr(s[n], attr) - getattr(s[72], attr)) <= s[72].side_mean * h * h / 4


def test_toolfaces_refuses_nonsense():
    from drillstring.errors import CaseError
    with pytest.raises(CaseError, match="toolfaces"):
        toolfaces(0)
    np.testing.assert_allclose(toolfaces(4), np.radians([0, 90, 180, 270]))


def test_static_result_keeps_the_bit_reaction(make_case, tmp_path):
    """StaticResult.bit_reaction: per load case, hole frame [t, h, r], −WOB along t when rotating
    (the wall's friction on the gauge is then all across the hole); it survives save/load
    (netCDF) and equals the steering sweep's force at the same toolface."""
    from drillstring.fem.analysis import static_analysis
    from drillstring.fem.results import StaticResult
    from drillstring.tnd.loadcases import LoadCase
    case = make_case(inc_deg=30.0)
    lc = LoadCase("rotary_drilling", wob=case.operation.wob, rpm=2 * np.pi)
    res = static_analysis(case, load_cases=[lc])
    assert res.bit_reaction.shape == (1, 3)
    assert res.bit_reaction[0, 0] == pytest.approx(-case.operation.wob, rel=1e-9)
    back = StaticResult.load(res.save(tmp_path / "s.nc"))
    np.testing.assert_array_equal(back.bit_reaction, res.bit_reaction)
    f = static_sweep(case, np.array([0.0]), rpm=2 * np.pi)
    # the same equilibrium (rotating friction, toolface 0), to the solve's tolerance
    np.testing.assert_allclose([-f.build[0], -f.walk[0]], res.bit_reaction[0, 1:], rtol=1e-6, atol=1e-3)
