"""Build tendency: the equilibrium build rate of a bent motor against the three-point geometry."""
from __future__ import annotations

import math

import pytest

from drillstring.post.build_tendency import (RAD_PER_M_TO_DEG_PER_30M, arc_case, bent_bha_three_point,
                                             equilibrium_build_rate, three_point_build_rate)


def test_three_point_formula():
    """Circle through bit, bend and stabilizer: κ = 2 sin γ / |AC| ≈ 2γ/(L1 + L2); with a second
    stabilizer in line with the upper part, the bit's offset δ = L1 sin γ from that line at
    distance x from the first stabilizer gives κ ≈ 2δ / (x (x + L3))."""
    g = math.radians(1.25)
    assert three_point_build_rate(2.0, 8.0, g) == pytest.approx(2 * g / 10.0, rel=1e-3)
    x = 8.0 + 2.0 * math.cos(g)
    assert three_point_build_rate(2.0, 8.0, g, 6.0) == pytest.approx(2 * 2.0 * math.sin(g) / (x * (x + 6.0)), rel=2e-3)
    assert three_point_build_rate(2.0, 8.0, 0.0, 6.0) == 0.0


def test_arc_case_is_the_requested_arc(make_case):
    case = make_case(inc_deg=30.0)
    k = 3.0 / RAD_PER_M_TO_DEG_PER_30M
    tr = arc_case(case, k).trajectory()
    # minimum curvature through stations of one circle: the circle, to round-off
    assert tr.dls[1:] == pytest.approx(k, rel=1e-9)
    assert math.degrees(tr.inc[-1]) == pytest.approx(30.0, abs=1e-9)
    assert math.degrees(tr.inc[0]) < 30.0               # building: lower inclination up-hole


def _two_stabilizer_bha(make_case, E):
    """Bit (a point), 140 mm motor with a 1.25° bend 1.5 m up, two full-gauge stabilizers with short
    blades (no wall clearance, little tilt restraint) 6.5 m apart, a steel collar above; nearly
    weightless (ρ = 500 kg/m³, no mud) and 10° at the bit so that geometry, not gravity, decides;
    the motor's 38 mm clearance keeps the bend off the wall."""
    def stab():
        return {"kind": "stabilizer", "od": "172 mm", "id": "71.4 mm", "blade_od": "215.9 mm",
                "blade_length": "0.04 m", "length": "0.5 m", "E": E, "rho": 500}
    comps = [{"kind": "bit", "od": "215.9 mm", "length": "0 m"},
             {"kind": "motor", "od": "140 mm", "id": "80 mm", "length": "7.0 m", "bend_angle": "1.25 deg",
              "bend_position": "1.5 m", "motor_speed": "180 rpm", "E": E, "rho": 500},
             stab(), {"kind": "drill_collar", "od": "165 mm", "id": "71.4 mm", "length": "6 m", "E": E, "rho": 500},
             stab(), {"kind": "drill_collar", "od": "165 mm", "id": "71.4 mm", "length": "20 m", "rho": 500}]
    return make_case(inc_deg=10.0, components=comps, wob="1 kN", mud="0 sg")


def test_equilibrium_build_rate_tends_to_three_point_geometry(make_case):
    """Sliding at toolface 0: the FE's equilibrium build rate of a stiff BHA (E = 1000 GPa) lies within
    10 % of the three-point circle through the bit and both stabilizers (1.13°/30 m); with steel the
    BHA bends between its contacts and the gap is wider: the difference is bending flexibility."""
    xtol = 0.005 / RAD_PER_M_TO_DEG_PER_30M
    stiff = _two_stabilizer_bha(make_case, "1000 GPa")
    k3 = bent_bha_three_point(stiff)["bit_two_stabilizers"]
    k_stiff = equilibrium_build_rate(stiff, xtol=xtol)
    k_steel = equilibrium_build_rate(_two_stabilizer_bha(make_case, "207 GPa"), xtol=xtol)
    # measured: 1.227 (stiff) and 1.471 (steel) against 1.128°/30 m
    assert abs(k_stiff - k3) < 0.10 * k3
    assert abs(k_steel - k3) > abs(k_stiff - k3)
    assert k_steel > k_stiff > k3 > 0


def test_well_b_builds_sliding_and_holds_rotating():
    """Well B with a point bit: sliding at toolface 0 builds several °/30 m, below the bit–bend–
    stabilizer geometric bound; rotating, the tendency is a fraction of a degree per 30 m (the
    paper's field check, Table 3: 0.04–0.71°/30 m in the rotary intervals)."""
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parents[2]
    sys.path.insert(0, str(root / "examples" / "bent_motor_well_b"))
    from study_steering import point_bit
    from drillstring.case import load_case
    case = point_bit(load_case(root / "examples" / "bent_motor_well_b" / "case.toml"))
    xtol = 0.02 / RAD_PER_M_TO_DEG_PER_30M   # °/30 m: the bounds below are coarse
    k_slide = equilibrium_build_rate(case, "sliding", xtol=xtol) * RAD_PER_M_TO_DEG_PER_30M
    k_rot = equilibrium_build_rate(case, "rotating", n=6, xtol=xtol) * RAD_PER_M_TO_DEG_PER_30M
    k3 = bent_bha_three_point(case)["bit_bend_stabilizer"] * RAD_PER_M_TO_DEG_PER_30M
    assert 2.0 < k_slide < k3
    assert abs(k_rot) < 1.0
