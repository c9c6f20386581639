"""Seed 002's wellbore-stability arithmetic by hand: contact area (eqs. 8–11, Table 7), damaging
force (eq. 7), collision extrapolation (eqs. 13–16), instability coefficient (eq. 12, Table 8)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from drillstring.post.contact_area import chord_length, contact_area, surround_angle
from drillstring.post.stability import damaging_force, intervals, predicted_collisions

D_HOLE = 0.3302                     # m, Table 1
DP, DC = 0.1492, 0.2032             # m, drill pipe and collar OD, Table 1
# the clay thickness δ each Table 7 area implies (the paper gives neither δ nor L; L = 1 m):
# one δ cannot give both areas (S ≈ l L/2 and l_DC/l_DP ≈ 1.393 for any δ; Table 7: 1.456)
DELTA_DP, DELTA_DC = 3.930e-6, 4.290e-6


def hand_area(do, di, delta, pi=3.14):
    """Eqs. 8–11 written out as the paper prints them, L = 1 m."""
    gap = (do - di) / 2
    l = 2 * math.sqrt(0.5 * ((do - delta) ** 2 / 4 + di ** 2 / 4)
                      - ((do - delta) ** 2 / 4 - di ** 2 / 4) ** 2 / (4 * gap ** 2) - gap ** 2 / 4)
    alpha = math.degrees(math.asin(l / di))
    return pi * di / 360 * alpha * 1.0


@pytest.mark.parametrize("di, delta, table", [(DP, DELTA_DP, 7.31e-4), (DC, DELTA_DC, 10.64e-4)])
def test_table7_contact_areas_by_hand(di, delta, table):
    S = float(contact_area(D_HOLE, di, delta, pi=3.14))
    assert S == pytest.approx(hand_area(D_HOLE, di, delta), rel=1e-12)       # the same formula
    assert abs(S - table) <= 0.01 * table                                     # Table 7, the 1 %
    # with the true π the area differs by 0.05 %: the paper's π = 3.14 does not matter
    assert float(contact_area(D_HOLE, di, delta)) == pytest.approx(S * math.pi / 3.14, rel=1e-12)


def test_one_clay_thickness_cannot_give_both_table7_areas():
    for delta in (1e-6, 4e-6, 1e-5, 1e-4):
        r = float(contact_area(D_HOLE, DC, delta) / contact_area(D_HOLE, DP, delta))
        assert 1.38 < r < 1.40                      # Table 7: 10.64 / 7.31 = 1.456


def test_chord_is_the_intersection_of_the_two_circles():
    # independent geometry: hole circle radius R = (d_o − δ)/2 at the origin, string circle radius
    # r = d_i/2 centred Δ away; intersect them numerically
    for di, delta in ((DP, 2e-4), (DC, 1e-3), (0.25, 5e-3)):
        R, r, gap = (D_HOLE - delta) / 2, di / 2, (D_HOLE - di) / 2
        x = (gap ** 2 + R ** 2 - r ** 2) / (2 * gap)          # abscissa of the intersection points
        y = math.sqrt(R ** 2 - x ** 2)
        assert float(chord_length(D_HOLE, di, delta)) == pytest.approx(2 * y, rel=1e-9)
        assert float(surround_angle(D_HOLE, di, delta)) == pytest.approx(math.degrees(math.asin(2 * y / di)), rel=1e-9)


def test_limits_of_the_contact_area():
    assert float(contact_area(D_HOLE, DP, 0.0)) == 0.0                          # tangent circles: a line
    # a packed-hole centralizer (OD = hole): the whole circumference
    assert float(contact_area(D_HOLE, D_HOLE, 1e-5)) == pytest.approx(math.pi * D_HOLE, rel=1e-12)


def test_damaging_force_eq7_by_hand():
    sigma = 79.5e6                       # Pa: Table 7's F_N(0)/S = 68.0 MPa over eq. 7's 0.855
    fat = np.array([[0.855, 0.85 * 0.8625, 0.85 * 0.75]])
    S = np.array([7.31e-4, 7.31e-4, 7.31e-4, 10.64e-4])
    N = np.array([0.0, 99.0, 100.0, 20000.0])
    FN, f = damaging_force(np.full(4, sigma), S, np.repeat(fat, 4, axis=0), N)
    hand = [0.855 * sigma * 7.31e-4, 0.855 * sigma * 7.31e-4, 0.85 * 0.8625 * sigma * 7.31e-4,
            0.85 * 0.75 * sigma * 10.64e-4]
    np.testing.assert_allclose(FN, hand, rtol=1e-12)
    # Table 7 at 0 collisions: 49 640 N (DP) and 72 352 N (DC), within 0.2 % (S of the Table)
    assert FN[0] == pytest.approx(49640, rel=2e-3)
    assert 0.855 * sigma * 10.64e-4 == pytest.approx(72352, rel=2e-3)


def test_collision_extrapolation_eqs_13_to_16_by_hand():
    per_m, T1, S, do = np.array([40.0]), 2.0, np.array([7.31e-4]), np.array([D_HOLE])
    A = math.pi * D_HOLE / 7.31e-4                   # eq. 16: contact patches per metre of wall
    T = 157.6 / (5.0 / 3600)                         # BHA 157.6 m drilled at 5 m/h, eq. 15 as a time
    N = predicted_collisions(per_m, T1, S, do, T)
    assert float(N[0]) == pytest.approx(40.0 / (T1 * A) * T, rel=1e-12)
    assert float(predicted_collisions(per_m, T1, S, do)[0]) == pytest.approx(40.0 / A, rel=1e-12)


def test_dangerous_intervals_table8():
    dist = np.arange(10.0)[::-1]
    n = np.array([0.2, 1.0, 1.3, 0.9, 0.1, 2.0, 0.5, 0.99, 1.01, 3.0])
    comp = np.array(["DP"] * 5 + ["DC"] * 5)
    out = intervals(dist, 100 + (9 - dist), n, comp)
    assert [(r["from_distance_m"], r["to_distance_m"]) for r in out] == [(0.0, 1.0), (4.0, 4.0), (7.0, 8.0)]
    assert out[0]["max_instability_coefficient"] == 3.0 and out[2]["components"] == "DP"
