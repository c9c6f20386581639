"""Minimum-curvature trajectory against published reference wells (validation README §1)."""
from pathlib import Path

import numpy as np
import pytest

from drillstring.well.survey_file import read_survey_csv
from drillstring.well.trajectory import RAD_PER_M_TO_DEG_PER_30M, Trajectory

DATA = Path(__file__).resolve().parents[1] / "data" / "surveys"
FT = 0.3048


def _load(name, md_unit="m"):
    md, inc, azi = read_survey_csv(DATA / name, md_unit=md_unit)
    ref = np.genfromtxt(DATA / name, delimiter=",", names=True, comments="#")
    return Trajectory(md, inc, azi), ref


def test_iscwsa1_metres():
    traj, ref = _load("iscwsa1_wellpath_md_inc_azi_tvd.csv")
    # tolerance 0.006 m: the published TVD is printed to 0.01 m (README §1)
    assert np.max(np.abs(traj.tvd - ref["tvd"])) < 0.006
    assert traj.tvd[-1] == pytest.approx(3521.06, abs=0.006)
    assert traj.north[-1] == pytest.approx(1530.73, abs=0.006)
    assert traj.east[-1] == pytest.approx(5712.75, abs=0.006)


def test_iscwsa2_feet_turn_through_north():
    traj, ref = _load("iscwsa2_wellpath_md_inc_azi_tvd.csv", md_unit="ft")
    tvd_ft = traj.tvd / FT
    # 0.05 ft: the angles of this well are printed rounded (README §1)
    assert np.max(np.abs(tvd_ft - ref["tvd"])) < 0.05
    assert tvd_ft[-1] == pytest.approx(9816.02, abs=0.05)
    # the azimuth runs from 2° through north to 220°: no interval may see a spurious ~360° turn
    assert np.max(np.abs(traj.turn_rate)) * RAD_PER_M_TO_DEG_PER_30M < 30


def test_iscwsa3_above_90_deg_tvd_decreasing():
    traj, ref = _load("iscwsa3_wellpath_md_inc_azi_tvd.csv")
    assert np.max(np.degrees(traj.inc)) > 90
    assert np.any(np.diff(traj.tvd) < 0)  # the well climbs
    assert np.max(np.abs(traj.tvd - ref["tvd"])) < 0.05


@pytest.mark.parametrize("name", sorted(p.name for p in (DATA / "iscwsa_clearance").glob("*.csv")))
def test_iscwsa_clearance_set(name):
    path = DATA / "iscwsa_clearance" / name
    ref = np.genfromtxt(path, delimiter=",", names=True, comments="#", skip_header=1)
    md, inc, azi = read_survey_csv(path)
    # the first station is the tie-in (slot offset, or the sidetrack point on the reference well)
    traj = Trajectory(md, inc, azi, tie_in=(ref["north"][0], ref["east"][0], ref["tvd"][0]))
    # 0.006 m: positions printed to 0.01 m (README §1)
    for got, want in ((traj.tvd, ref["tvd"]), (traj.north, ref["north"]), (traj.east, ref["east"])):
        assert np.max(np.abs(got - want)) < 0.006


@pytest.mark.parametrize("name", ["well9.csv", "well10.csv"])
def test_wellpathpy_field_wells_feet(name):
    path = DATA / "wellpathpy" / name
    md, inc, azi = read_survey_csv(path)  # header says "( ft )"
    ref = np.genfromtxt(path, delimiter=",", skip_header=1)
    traj = Trajectory(md, inc, azi)
    tvd_ft = traj.tvd / FT
    # relative 1e-7 (README §1): same algorithm, floating-point agreement
    np.testing.assert_allclose(tvd_ft, ref[:, 3], rtol=1e-7, atol=1e-7)


def test_wellpathpy_mock_min_curvature_columns():
    ref = np.genfromtxt(DATA / "wellpathpy" / "mock_data_set.csv", delimiter=",", names=True)
    traj = Trajectory.from_degrees(ref["md"], ref["inc"], ref["azi"])
    # 1e-5 m (README §1)
    np.testing.assert_allclose(traj.tvd, ref["tvd_minc"], atol=1e-5)
    np.testing.assert_allclose(traj.north, ref["mN_minc"], atol=1e-5)
    np.testing.assert_allclose(traj.east, ref["mE_minc"], atol=1e-5)


def test_regression_five_stations():
    traj = Trajectory.from_degrees([10, 20, 30, 40, 50], [10, 35, 55, 75, 90], [45] * 5)
    np.testing.assert_allclose(traj.tvd - traj.tvd[0], [0, 9.16568053, 16.20090348, 20.4056626, 21.70720016], atol=1e-8)
    ne = [0, 2.68456567, 7.65921952, 14.03529686, 21.02586714]
    np.testing.assert_allclose(traj.north - traj.north[0], ne, atol=1e-8)
    np.testing.assert_allclose(traj.east - traj.east[0], ne, atol=1e-8)
    np.testing.assert_allclose(traj.dls_deg_per_30m, [0, 75, 60, 60, 45], atol=1e-9)


def test_seed004_table3_positions_and_overall_angle():
    """Well B (seed 004 Table 3): positions from its first row; the 'overall angle' column."""
    path = DATA / "seed004_well_b_table3.csv"
    ref = np.genfromtxt(path, delimiter=",", comments="#", skip_header=3)
    md, inc, azi = read_survey_csv(path)
    traj = Trajectory(md, inc, azi, tie_in=(ref[0, 4], ref[0, 5], ref[0, 3]))
    # 0.011 m: positions printed to 0.01 m and angles to 0.01°, which over 29 m moves a station
    # by up to ~5 mm; errors accumulate over 19 intervals partly cancelling (seen max 8 mm)
    for got, want in ((traj.tvd, ref[:, 3]), (traj.north, ref[:, 4]), (traj.east, ref[:, 5])):
        assert np.max(np.abs(got - want)) < 0.011
    # The paper's "overall angle (°/30 m)" is our dogleg severity divided by 3, i.e. the dogleg
    # per 10 m. Check to the printing precision (3 decimals, angles rounded to 0.01°).
    dls = traj.dls_deg_per_30m[1:]
    np.testing.assert_allclose(ref[1:, 6], dls / 3.0, atol=0.004, rtol=0.02)


def test_interpolation_on_the_arc_is_exact_for_a_circle():
    R = 572.96  # 3°/30 m build
    md = np.array([0.0, 300.0, 1200.0])
    traj = Trajectory(md, [0.0, 0.0, 900.0 / R], [0.0, 0.0, 0.0])
    s = np.linspace(300, 1200, 37)
    p = traj.at(s)
    phi = (s - 300) / R
    np.testing.assert_allclose(p.xyz[:, 2], 300 + R * np.sin(phi), atol=1e-9)
    np.testing.assert_allclose(p.xyz[:, 0], R * (1 - np.cos(phi)), atol=1e-9)
    np.testing.assert_allclose(p.inc, phi, atol=1e-12)
    np.testing.assert_allclose(traj.curvature_at(s[1:]), 1 / R, rtol=1e-12)


def test_frames_orthonormal_and_high_side_up():
    traj = Trajectory.from_degrees([0, 500, 1000, 1500, 2000], [0, 0, 30, 90, 95], [0, 0, 355, 10, 10])
    p = traj.at(np.linspace(0, 2000, 81))
    F = p.frames
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", F, F), np.broadcast_to(np.eye(3), F.shape), atol=1e-12)
    # right-handed: r = t × h
    np.testing.assert_allclose(np.cross(p.tangent, p.high_side), p.right_side, atol=1e-12)
    # high side never points down; in vertical hole it is the azimuth reference (north here)
    assert np.all(p.high_side[:, 2] <= 1e-12)
    vertical = p.inc < 1e-9
    np.testing.assert_allclose(p.high_side[vertical], [[1, 0, 0]] * int(vertical.sum()), atol=1e-12)


def test_azimuth_wrap_through_north_is_a_small_turn():
    traj = Trajectory.from_degrees([0, 100, 130], [45, 45, 45], [352, 352, 2])
    assert np.degrees(traj.turn_rate[2] * 30) == pytest.approx(10.0, abs=1e-9)
    p = traj.at([115.0])
    assert np.degrees(p.azi[0]) == pytest.approx(357.0, abs=0.05)  # midway through north
    assert traj.dls_deg_per_30m[2] < 8.0  # a 10° turn at 45° inclination, not 350°
