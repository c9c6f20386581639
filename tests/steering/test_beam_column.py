"""The static FE's bit reaction against a hand beam-column calculation (Lubinski–Woods type).

A single-stabilizer pendulum BHA in a horizontal hole: a point bit (pinned on the hole axis),
one collar span of length L, and the stabilizer at the model's top, clamped on the hole axis
(the packed collars above hold it parallel to the hole). In a horizontal hole the axial force
is the WOB all along (no weight along the hole), so the span is a beam-column under constant
compression P and uniform lateral load q (buoyed weight):

    EI y'''' + P y'' = q,   y(0) = y''(0) = 0 (bit),  y(L) = y'(L) = 0 (stabilizer)

with y = A + Bx + C cos kx + D sin kx + q x²/(2P), k² = P/EI, and the bit reaction (y down)
R = EI y'''(0) + P y'(0); without axial load R = −3qL/8. The hole is wide enough that the
collar never touches the wall.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from drillstring.fem.analysis import bit_reaction
from drillstring.fem.build import bit_loads, fe_model
from drillstring.fem.static import kinematic_velocity, solve_static

OD, ID, L, E, RHO, MUD, G = 0.165, 0.0714, 15.0, 207e9, 7850.0, 1200.0, 9.80665


def hand_bit_reaction(q, P, EI, L):
    """R (N, + in the direction of q) at the pinned end of a pinned–clamped beam-column."""
    if P == 0.0:
        return -3.0 * q * L / 8.0
    k = math.sqrt(P / EI)
    # unknowns A, B, C, D; rows: y(0), y''(0), y(L), y'(L)
    M = np.array([[1, 0, 1, 0],
                  [0, 0, -k * k, 0],
                  [1, L, math.cos(k * L), math.sin(k * L)],
                  [0, 1, -k * math.sin(k * L), k * math.cos(k * L)]])
    rhs = -np.array([0.0, q / P, q * L * L / (2 * P), q * L / P])
    A, B, C, D = np.linalg.solve(M, rhs)
    y1 = B + D * k                   # y'(0) (the particular part's slope is 0 at x = 0)
    y3 = -D * k ** 3                 # y'''(0)
    return EI * y3 + P * y1


def test_hand_calculation_limits():
    """The closed form tends to −3qL/8 as P → 0, and compression lowers the pendulum force
    (the span bows further and the clamp takes more: Lubinski–Woods' "more weight, less
    pendulum")."""
    EI = E * math.pi / 64 * (OD ** 4 - ID ** 4)
    assert hand_bit_reaction(1000.0, 1.0, EI, L) == pytest.approx(-3 * 1000.0 * L / 8, rel=1e-6)
    assert abs(hand_bit_reaction(1000.0, 2e5, EI, L)) < abs(hand_bit_reaction(1000.0, 0.0, EI, L))


@pytest.mark.parametrize("wob", [0.0, 100e3, 200e3])
def test_pendulum_bit_reaction_matches_beam_column(make_case, wob):
    survey = [{"md": 0.0, "inc": "90 deg", "azi": "0 deg"}, {"md": 300.0, "inc": "90 deg", "azi": "0 deg"}]
    comps = [{"kind": "bit", "od": "215.9 mm", "length": "0 m"},
             {"kind": "drill_collar", "od": f"{OD * 1e3} mm", "id": f"{ID * 1e3} mm", "length": f"{L} m"}]
    case = make_case(survey=survey, components=comps, hole="444.5 mm", wob=f"{wob} N", mud="1.2 sg")
    model, _, _ = fe_model(case)
    model.set_loads(bit_loads(model, wob, 0.0))
    st = solve_static(model, kinematic_velocity(model, 0.0, 0.0))
    R_fe = bit_reaction(model, st)
    q = RHO * math.pi / 4 * (OD ** 2 - ID ** 2) * G * (1 - MUD / RHO)   # buoyed weight, N/m
    EI = E * math.pi / 64 * (OD ** 4 - ID ** 4)
    R = hand_bit_reaction(q, wob, EI, L)
    # gravity is −h in a horizontal hole: y down is −h, so the FE's h reaction is −R. 0.5 %:
    # 0.5 m cubic elements with a consistent geometric stiffness and Timoshenko shear (both
    # below 1e-3 here); the FE's large-rotation terms are ~1e-4 at these slopes
    assert R_fe[1] == pytest.approx(-R, rel=5e-3)
    assert abs(R_fe[2]) < 1e-6 * abs(R)
    assert R_fe[0] == pytest.approx(-wob, abs=1e-6 * max(wob, 1.0))
    assert np.max(model.contact_normal(st.q_full)) == 0.0     # the collar stays off the wall
