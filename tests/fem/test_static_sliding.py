"""Static FE equilibrium of a string slid with WOB until its vertical pipe buckles (issue 17).

The well: vertical to 300 m, 8 °/30 m build to 70°, hold to 600 m, 152.4 mm hole, collars,
HWDP and drill pipe, no buoyancy. Sliding at 55 kN the soft string puts the neutral point at
166 m MD: 134 m of vertical drill pipe carry up to 30 kN of compression, five times Lubinski's
vertical buckling load 1.94 (EI w²)^(1/3) ≈ 6 kN, so the straight pipe is a saddle and the
string must go to the wall. Newton with the half-clearance step cap stalled here (and the load
ramp from the soft-string guess with it: "no convergence at load factor 0.066"); the
pseudo-transient continuation of :mod:`drillstring.fem.static` converges.
"""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.case import case_from_dict
from drillstring.fem.build import bit_loads, fe_model
from drillstring.fem.static import StaticOptions, _norm, kinematic_velocity, solve_static
from drillstring.tnd import evaluate_case

WOB = 55e3


def _well():
    return case_from_dict({
        "name": "sliding buckling test well",
        "well": {"plan": {"azimuth": "0 deg", "station_step": "10 m", "td": "600 m",
                          "segment": [{"kind": "vertical", "to_md": "300 m"},
                                      {"kind": "build", "build_rate": "8 deg/30 m", "to_inc": "70 deg"},
                                      {"kind": "hold", "to_md": "600 m"}]}},
        "hole": [{"kind": "open_hole", "md_top": "0 m", "diameter": "152.4 mm", "friction": 0.3}],
        "mud": {"density": "0 kg/m3"},
        "string": {"component": [
            {"kind": "bit", "od": "152.4 mm", "length": "0.3 m"},
            {"kind": "drill_collar", "od": "120 mm", "id": "57.2 mm", "length": "27 m"},
            {"kind": "heavy_weight", "catalogue": "4 in HWDP", "length": "90 m"},
            {"kind": "drill_pipe", "catalogue": "4 in DP 14 ppf", "length": "fill"}]},
        "operation": {"wob": "55 kN", "rpm": "60 rpm", "friction": 0.3},
        "mesh": {"element_length": "15 m", "bha_element_length": "3 m"},
    })


@pytest.fixture(scope="module")
def solved():
    case = _well()
    model, _, _ = fe_model(case)
    model.set_loads({})
    ref = solve_static(model, kinematic_velocity(model, 0.0, 2 * np.pi))    # rotating off bottom: no axial friction
    model.set_loads(bit_loads(model, WOB, 0.0))
    v = kinematic_velocity(model, 1.0, 0.0)                                   # slid down-hole
    st = solve_static(model, v)
    return case, model, ref, st, v


def test_sliding_past_buckling_converges(solved):
    case, model, ref, st, v = solved
    scale = _norm(model.gravity_full + model.loads_full) + _norm(model.f0) + 1.0
    assert st.residual_norm <= StaticOptions().tol * scale
    # the compressed vertical pipe has buckled onto the wall: between the neutral point and the
    # kick-off most nodes lie at the clearance (the straight saddle has them on the axis)
    qn = st.q_full.reshape(-1, 6)
    rad = np.hypot(qn[:, 1], qn[:, 2])
    clr = np.full(model.n_nodes, np.nan)
    clr[model.contact_nodes] = model.contact_clearance
    zone = (model.node_md > 200.0) & (model.node_md < 295.0)
    assert np.mean(rad[zone] > 0.9 * clr[zone]) > 0.5
    # and its axial force there is compression beyond Lubinski's load (the buckled state)
    P = model.axial_forces(st.q_full)
    assert P[np.searchsorted(model.node_md, 280.0)] < -15e3


def test_sliding_drag_is_the_wall_friction(solved):
    """Reading 2 of seed 000's lowering friction, H_ref − H − WOB, equals Σ of the wall friction."""
    case, model, ref, st, v = solved
    fc = model.contact_force(st.q_full, v)[0].reshape(-1, 6)
    friction = float(np.sum(np.abs(fc[:, 0])))                # axial friction on the string, N
    h_ref, h = -ref.reactions[0], -st.reactions[0]
    # 3 %: the bending shear of the buckled pipe and of the collars in the build carries that
    # much of the axial balance (the soft string's identity is exact)
    assert h_ref - h - WOB == pytest.approx(friction, rel=0.03)
    # the soft string lacks the buckled pipe's wall force: the FE slides with more drag, by
    # less than 10 % of the hook load here (3.4 kN of 37 kN measured)
    ss = evaluate_case(case)["sliding"].hook_load
    assert h < ss
    assert h == pytest.approx(ss, rel=0.10)
